#pragma once
/// MCAP files (https://mcap.dev/spec, major version 0), written and read without a third-party
/// library: what `tabv bag record | info | play` use. No DDS here.
///
/// The writer produces: magic, Header, then in the data section the Schema and Channel records
/// (outside chunks, each before its first use) and the messages in Chunks of about
/// `chunk_size_bytes` (compression none, CRC32 of the records), each chunk followed by one Message
/// Index per channel it holds; DataEnd; the summary section (every Schema, every Channel, one
/// Statistics record, one Chunk Index per chunk), one Summary Offset per summary group; Footer
/// (with the summary CRC), magic. A file is complete only after finish() (the destructor calls it).
///
/// The reader validates the magic at both ends, the footer, the summary offsets, the summary CRC
/// and each chunk's CRC, and reads messages in the order the chunk indexes give.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "tabv/config/error.hpp"  // tabv::Error (no DDS here)

namespace tabv::introspect::mcap {

/// An unreadable or malformed MCAP file; the message names the file and what is wrong.
class FormatError : public Error {
 public:
  using Error::Error;
};

struct Schema {
  uint16_t id = 0;
  std::string name;
  std::string encoding;  // e.g. "jsonschema"
  std::string data;
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "json"
  std::map<std::string, std::string> metadata;
};

struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      // ns
  uint64_t publish_time = 0;  // ns
  std::string_view data;      // valid until the next message is read
};

class Writer {
 public:
  struct Options {
    std::size_t chunk_size_bytes = 1 << 20;
    std::string profile;  // "" : no well-known profile
    std::string library = "tabv";
  };

  /// Creates (truncates) `path` and writes the magic and the header. Throws Error naming the file.
  Writer(const std::string& path, const Options& options);
  /// Finishes the file if finish() was not called (errors are then lost: call finish()).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Returns the new schema's id (1, 2, ...).
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  /// Returns the new channel's id (0, 1, ...).
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata);
  /// Log times should not decrease within a channel (the message indexes are in write order).
  void write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                     std::string_view data);
  /// Writes the last chunk, the summary and the footer, and closes the file. Throws Error on an
  /// I/O error. Idempotent.
  void finish();

  const Statistics& statistics() const { return stats_; }
  /// Bytes written to the file so far.
  uint64_t bytes_written() const { return offset_; }

 private:
  void write(std::string_view bytes);
  void flush_chunk();

  std::string path_;
  Options options_;
  std::FILE* file_ = nullptr;
  uint64_t offset_ = 0;
  std::vector<std::string> schema_records_;
  std::vector<std::string> channel_records_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics stats_;
  // The open chunk.
  std::string chunk_;
  uint64_t chunk_start_ = 0;
  uint64_t chunk_end_ = 0;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;  // (log time, offset)
};

/// An MCAP file's summary, read from its end; messages read on demand.
class Reader {
 public:
  /// Opens `path` and reads its summary. Throws FormatError ("FILE: what is wrong").
  explicit Reader(const std::string& path);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<uint16_t, Channel>& channels() const { return channels_; }
  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  uint64_t file_size() const { return size_; }

  /// Calls `on_message` for every message in chunk order (the order they were written), until it
  /// returns false. Throws FormatError for a bad chunk.
  void read_messages(const std::function<bool(const Message&)>& on_message) const;

 private:
  std::string read_at(uint64_t offset, uint64_t size) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  uint64_t size_ = 0;
  std::string profile_;
  std::string library_;
  std::map<uint16_t, Schema> schemas_;
  std::map<uint16_t, Channel> channels_;
  Statistics stats_;
  bool have_statistics_ = false;
  std::vector<ChunkIndex> chunk_indexes_;
};

/// CRC-32 (ISO-HDLC, the one of zlib and MCAP) of `data`, continuing from `crc` (0 to start).
uint32_t crc32(std::string_view data, uint32_t crc = 0);

}  // namespace tabv::introspect::mcap
