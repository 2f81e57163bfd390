#pragma once
/// Helpers for the generated C message types: ownership of sample memory (strings and sequences
/// are heap memory that dds_sample_free releases) and sequence filling.
///
///     tabv::Message<tabv_msgs_Ping> msg;             // zeroed; contents freed on destruction
///     tabv::set_string(msg->text, "hello");
///     tabv::resize_sequence(msg->samples, 3);         // msg->samples._buffer[0..2]
///     pub.publish(*msg);
///
/// A sequence may also borrow caller memory (no copy into the sample, useful for large clouds):
///     tabv::borrow_sequence(msg->xyz, points.data(), points.size());   // _release = false
#include <dds/dds.h>

#include <cstring>
#include <string>
#include <type_traits>

#include "tabv/msgs.hpp"

namespace tabv {

/// Owns one sample of the generated type T. Non-copyable; movable.
template <class T>
class Message {
 public:
  Message() { std::memset(&sample_, 0, sizeof sample_); }
  ~Message() { dds_sample_free(&sample_, MsgTraits<T>::descriptor(), DDS_FREE_CONTENTS); }
  Message(const Message&) = delete;
  Message& operator=(const Message&) = delete;
  T* operator->() { return &sample_; }
  const T* operator->() const { return &sample_; }
  T& operator*() { return sample_; }
  const T& operator*() const { return sample_; }
  T& get() { return sample_; }

 private:
  T sample_;
};

/// Replaces a string member (frees the old value).
inline void set_string(char*& field, const std::string& value) {
  dds_string_free(field);
  field = dds_string_dup(value.c_str());
}

/// Resizes a sequence member to `n` elements it owns (_release = true). New elements are zeroed;
/// existing ones are kept. Allocates only when growing past the current capacity.
template <class Seq>
void resize_sequence(Seq& seq, uint32_t n) {
  using Elem = std::remove_pointer_t<decltype(seq._buffer)>;
  static_assert(std::is_trivially_copyable_v<Elem> || std::is_class_v<Elem>,
                "sequence element must be a generated type");
  if (n > seq._maximum || !seq._release) {
    Elem* buffer = static_cast<Elem*>(dds_alloc(sizeof(Elem) * (n == 0 ? 1 : n)));
    std::memset(static_cast<void*>(buffer), 0, sizeof(Elem) * (n == 0 ? 1 : n));
    if (seq._buffer != nullptr) {
      std::memcpy(static_cast<void*>(buffer), seq._buffer, sizeof(Elem) * std::min(seq._length, n));
      if (seq._release) dds_free(seq._buffer);
    }
    seq._buffer = buffer;
    seq._maximum = n;
    seq._release = true;
  } else if (n > seq._length) {
    std::memset(static_cast<void*>(seq._buffer + seq._length), 0, sizeof(Elem) * (n - seq._length));
  }
  seq._length = n;
}

/// Points a sequence at caller-owned memory (not freed with the sample). The memory must stay valid
/// until the sample is published. Frees an owned buffer first.
template <class Seq, class Elem>
void borrow_sequence(Seq& seq, Elem* data, size_t n) {
  if (seq._release && seq._buffer != nullptr) dds_free(seq._buffer);
  seq._buffer = data;
  seq._length = static_cast<uint32_t>(n);
  seq._maximum = static_cast<uint32_t>(n);
  seq._release = false;
}

}  // namespace tabv
