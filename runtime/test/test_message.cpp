#include <gtest/gtest.h>

#include <vector>

#include "tabv/runtime/message.hpp"

namespace tabv {
namespace {

TEST(Message, SequencesAndStringsAreOwnedAndFreed) {
  Message<tabv_msgs_Ping> m;
  set_string(m->text, "hello");
  set_string(m->text, "again");  // frees the first
  EXPECT_STREQ(m->text, "again");
  resize_sequence(m->samples, 3);
  m->samples._buffer[2] = 7.0;
  resize_sequence(m->samples, 10);  // grows, keeps content, zeroes the rest
  EXPECT_EQ(m->samples._length, 10u);
  EXPECT_EQ(m->samples._buffer[2], 7.0);
  EXPECT_EQ(m->samples._buffer[9], 0.0);
  resize_sequence(m->samples, 2);  // shrinks without reallocating
  EXPECT_EQ(m->samples._length, 2u);
  EXPECT_GE(m->samples._maximum, 10u);
}

TEST(Message, BorrowedSequenceIsNotFreed) {
  std::vector<float> points(30, 1.5f);
  {
    Message<tabv_msgs_PointCloud> m;
    borrow_sequence(m->xyz, points.data(), points.size());
    EXPECT_FALSE(m->xyz._release);
    EXPECT_EQ(m->xyz._length, 30u);
  }  // destroying m must not free `points`
  EXPECT_EQ(points[29], 1.5f);
}

}  // namespace
}  // namespace tabv
