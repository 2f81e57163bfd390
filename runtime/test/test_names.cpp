#include <gtest/gtest.h>

#include "tabv/runtime/error.hpp"
#include "tabv/runtime/names.hpp"

namespace tabv {
namespace {

TEST(Names, Resolution) {
  EXPECT_EQ(resolve_topic_name("ping", "/", "talker"), "/ping");
  EXPECT_EQ(resolve_topic_name("ping", "/demo", "talker"), "/demo/ping");
  EXPECT_EQ(resolve_topic_name("a/b", "/demo/x", "talker"), "/demo/x/a/b");
  EXPECT_EQ(resolve_topic_name("/abs", "/demo", "talker"), "/abs");
  EXPECT_EQ(resolve_topic_name("~/status", "/demo", "talker"), "/demo/talker/status");
  EXPECT_EQ(resolve_topic_name("~/status", "/", "talker"), "/talker/status");
  EXPECT_EQ(full_component_name("/", "sim"), "/sim");
  EXPECT_EQ(full_component_name("/a", "sim"), "/a/sim");
}

TEST(Names, InvalidNamesAreRejectedWithReason) {
  std::string why;
  EXPECT_FALSE(is_valid_topic_name("", &why));
  EXPECT_EQ(why, "the name is empty");
  EXPECT_FALSE(is_valid_topic_name("a//b", &why));
  EXPECT_EQ(why, "the name has an empty segment ('//')");
  EXPECT_FALSE(is_valid_topic_name("a/", &why));
  EXPECT_FALSE(is_valid_topic_name("a-b", &why));
  EXPECT_EQ(why, "the name has the character '-' (allowed: letters, digits, '_', '/', a leading '~/')");
  EXPECT_FALSE(is_valid_topic_name("a~b", &why));
  EXPECT_TRUE(is_valid_topic_name("~/x"));
  EXPECT_TRUE(is_valid_topic_name("/a/b_2"));
  EXPECT_THROW(resolve_topic_name("bad name", "/", "c"), Error);
  EXPECT_TRUE(is_valid_namespace("/"));
  EXPECT_TRUE(is_valid_namespace("/a/b"));
  EXPECT_FALSE(is_valid_namespace("a", &why));
  EXPECT_EQ(why, "a namespace starts with '/'");
  EXPECT_FALSE(is_valid_namespace("/~a"));
}

TEST(Names, RemapAppliesToResolvedNames) {
  RemapRules rules{{"/demo/ping", "/chatter"}};
  EXPECT_EQ(remap_topic(resolve_topic_name("ping", "/demo", "t"), rules), "/chatter");
  EXPECT_EQ(remap_topic(resolve_topic_name("pong", "/demo", "t"), rules), "/demo/pong");
}

}  // namespace
}  // namespace tabv
