// MCAP writing and reading from the format's public specification (https://mcap.dev/spec):
// records are <opcode u8><content length u64><content>, integers little-endian, strings and byte
// arrays prefixed by a u32 length (a chunk's records and a message's data excepted), maps and
// arrays by their u32 length in bytes.
#include "tabv/introspect/mcap.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <tuple>

namespace tabv::introspect::mcap {

namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);

enum Opcode : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

constexpr uint64_t kRecordPrefix = 1 + 8;
constexpr uint64_t kFooterContent = 8 + 8 + 4;
constexpr uint64_t kFooterRecord = kRecordPrefix + kFooterContent;

// ---- encoding -------------------------------------------------------------------------------

template <class T>
void put(std::string& out, T v) {
  char buf[sizeof(T)];
  for (std::size_t i = 0; i < sizeof(T); ++i) buf[i] = static_cast<char>((static_cast<uint64_t>(v) >> (8 * i)) & 0xff);
  out.append(buf, sizeof buf);
}

void put_string(std::string& out, std::string_view s) {
  put<uint32_t>(out, static_cast<uint32_t>(s.size()));
  out.append(s);
}

void put_string_map(std::string& out, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) {
    put_string(body, k);
    put_string(body, v);
  }
  put<uint32_t>(out, static_cast<uint32_t>(body.size()));
  out += body;
}

void put_u16_u64_map(std::string& out, const std::map<uint16_t, uint64_t>& m) {
  put<uint32_t>(out, static_cast<uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    put<uint16_t>(out, k);
    put<uint64_t>(out, v);
  }
}

std::string record(uint8_t opcode, const std::string& content) {
  std::string r;
  r.reserve(kRecordPrefix + content.size());
  r += static_cast<char>(opcode);
  put<uint64_t>(r, content.size());
  r += content;
  return r;
}

// ---- decoding -------------------------------------------------------------------------------

/// Thrown by Cursor when a field runs past its record; turned into a FormatError with context.
struct Truncated {};

class Cursor {
 public:
  explicit Cursor(std::string_view data) : data_(data) {}

  template <class T>
  T get() {
    need(sizeof(T));
    uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= uint64_t{static_cast<uint8_t>(data_[pos_ + i])} << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string_view bytes(uint64_t n) {
    need(n);
    const std::string_view s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::string string() { return std::string(bytes(get<uint32_t>())); }
  std::map<std::string, std::string> string_map() {
    Cursor body(bytes(get<uint32_t>()));
    std::map<std::string, std::string> m;
    while (!body.done()) {
      std::string k = body.string();
      m[k] = body.string();
    }
    return m;
  }
  std::map<uint16_t, uint64_t> u16_u64_map() {
    Cursor body(bytes(get<uint32_t>()));
    std::map<uint16_t, uint64_t> m;
    while (!body.done()) {
      const auto k = body.get<uint16_t>();
      m[k] = body.get<uint64_t>();
    }
    return m;
  }
  std::string_view rest() { return bytes(data_.size() - pos_); }
  bool done() const { return pos_ >= data_.size(); }
  std::size_t position() const { return pos_; }

 private:
  void need(uint64_t n) const {
    if (n > data_.size() - pos_) throw Truncated{};
  }
  std::string_view data_;
  std::size_t pos_ = 0;
};

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

}  // namespace

uint32_t crc32(std::string_view data, uint32_t crc) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  uint32_t c = ~crc;
  for (const char ch : data) c = table[(c ^ static_cast<uint8_t>(ch)) & 0xff] ^ (c >> 8);
  return ~c;
}

// ---- Writer ---------------------------------------------------------------------------------

Writer::Writer(const std::string& path, const Options& options) : path_(path), options_(options) {
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) throw Error("cannot create '" + path + "': " + std::strerror(errno));
  write(kMagic);
  std::string header;
  put_string(header, options_.profile);
  put_string(header, options_.library);
  write(record(kHeader, header));
  chunk_.reserve(options_.chunk_size_bytes + (options_.chunk_size_bytes >> 2));
}

Writer::~Writer() {
  try {
    finish();
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): a destructor must not throw
  }
}

void Writer::write(std::string_view bytes) {
  if (file_ == nullptr) throw Error("'" + path_ + "' is already finished");
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    throw Error("cannot write '" + path_ + "': " + std::strerror(errno));
  }
  offset_ += bytes.size();
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<uint16_t>(schema_records_.size() + 1);
  std::string c;
  put<uint16_t>(c, id);
  put_string(c, name);
  put_string(c, encoding);
  put_string(c, data);
  schema_records_.push_back(record(kSchema, c));
  write(schema_records_.back());
  stats_.schema_count = static_cast<uint16_t>(schema_records_.size());
  return id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<uint16_t>(channel_records_.size());
  std::string c;
  put<uint16_t>(c, id);
  put<uint16_t>(c, schema_id);
  put_string(c, topic);
  put_string(c, message_encoding);
  put_string_map(c, metadata);
  channel_records_.push_back(record(kChannel, c));
  write(channel_records_.back());
  stats_.channel_count = static_cast<uint32_t>(channel_records_.size());
  stats_.channel_message_counts[id] = 0;
  return id;
}

void Writer::write_message(uint16_t channel_id, uint32_t sequence, uint64_t log_time, uint64_t publish_time,
                           std::string_view data) {
  if (chunk_message_index_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_message_index_[channel_id].emplace_back(log_time, chunk_.size());
  chunk_ += static_cast<char>(kMessage);
  put<uint64_t>(chunk_, 2 + 4 + 8 + 8 + data.size());
  put<uint16_t>(chunk_, channel_id);
  put<uint32_t>(chunk_, sequence);
  put<uint64_t>(chunk_, log_time);
  put<uint64_t>(chunk_, publish_time);
  chunk_ += data;
  if (stats_.message_count == 0) {
    stats_.message_start_time = log_time;
    stats_.message_end_time = log_time;
  }
  ++stats_.message_count;
  ++stats_.channel_message_counts[channel_id];
  stats_.message_start_time = std::min(stats_.message_start_time, log_time);
  stats_.message_end_time = std::max(stats_.message_end_time, log_time);
  if (chunk_.size() >= options_.chunk_size_bytes) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index;
  index.message_start_time = chunk_start_;
  index.message_end_time = chunk_end_;
  index.chunk_start_offset = offset_;
  index.compressed_size = chunk_.size();
  index.uncompressed_size = chunk_.size();
  std::string head;
  const uint64_t content = 8 + 8 + 8 + 4 + 4 + 8 + chunk_.size();
  head += static_cast<char>(kChunk);
  put<uint64_t>(head, content);
  put<uint64_t>(head, chunk_start_);
  put<uint64_t>(head, chunk_end_);
  put<uint64_t>(head, chunk_.size());
  put<uint32_t>(head, crc32(chunk_));
  put_string(head, "");  // compression: none
  put<uint64_t>(head, chunk_.size());
  write(head);
  write(chunk_);
  index.chunk_length = kRecordPrefix + content;
  const uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_message_index_) {
    std::string c;
    put<uint16_t>(c, channel);
    put<uint32_t>(c, static_cast<uint32_t>(entries.size() * 16));
    for (const auto& [time, at] : entries) {
      put<uint64_t>(c, time);
      put<uint64_t>(c, at);
    }
    index.message_index_offsets[channel] = offset_;
    write(record(kMessageIndex, c));
  }
  index.message_index_length = offset_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  stats_.chunk_count = static_cast<uint32_t>(chunk_indexes_.size());
  chunk_.clear();
  chunk_message_index_.clear();
}

void Writer::finish() {
  if (file_ == nullptr) return;
  try {
    flush_chunk();
    std::string data_end;
    put<uint32_t>(data_end, 0);  // data section CRC: not computed (0 = not available)
    write(record(kDataEnd, data_end));

    // Summary section: one group per record kind, then their Summary Offsets.
    const uint64_t summary_start = offset_;
    std::string summary;
    std::vector<std::tuple<uint8_t, uint64_t, uint64_t>> groups;  // opcode, start, length
    auto group = [&](uint8_t opcode, const std::vector<std::string>& records) {
      if (records.empty()) return;
      const uint64_t start = summary_start + summary.size();
      for (const std::string& r : records) summary += r;
      groups.emplace_back(opcode, start, summary_start + summary.size() - start);
    };
    group(kSchema, schema_records_);
    group(kChannel, channel_records_);
    {
      std::string c;
      put<uint64_t>(c, stats_.message_count);
      put<uint16_t>(c, stats_.schema_count);
      put<uint32_t>(c, stats_.channel_count);
      put<uint32_t>(c, stats_.attachment_count);
      put<uint32_t>(c, stats_.metadata_count);
      put<uint32_t>(c, stats_.chunk_count);
      put<uint64_t>(c, stats_.message_start_time);
      put<uint64_t>(c, stats_.message_end_time);
      put_u16_u64_map(c, stats_.channel_message_counts);
      group(kStatistics, {record(kStatistics, c)});
    }
    std::vector<std::string> chunk_index_records;
    for (const ChunkIndex& ci : chunk_indexes_) {
      std::string c;
      put<uint64_t>(c, ci.message_start_time);
      put<uint64_t>(c, ci.message_end_time);
      put<uint64_t>(c, ci.chunk_start_offset);
      put<uint64_t>(c, ci.chunk_length);
      put_u16_u64_map(c, ci.message_index_offsets);
      put<uint64_t>(c, ci.message_index_length);
      put_string(c, ci.compression);
      put<uint64_t>(c, ci.compressed_size);
      put<uint64_t>(c, ci.uncompressed_size);
      chunk_index_records.push_back(record(kChunkIndex, c));
    }
    group(kChunkIndex, chunk_index_records);
    const uint64_t summary_offset_start = summary_start + summary.size();
    for (const auto& [opcode, start, length] : groups) {
      std::string c;
      put<uint8_t>(c, opcode);
      put<uint64_t>(c, start);
      put<uint64_t>(c, length);
      summary += record(kSummaryOffset, c);
    }
    // The footer's CRC covers the summary section, the summary offsets and the footer's fields
    // before the CRC itself.
    std::string footer;
    footer += static_cast<char>(kFooter);
    put<uint64_t>(footer, kFooterContent);
    put<uint64_t>(footer, summary_start);
    put<uint64_t>(footer, summary_offset_start);
    put<uint32_t>(footer, crc32(footer, crc32(summary)));
    write(summary);
    write(footer);
    write(kMagic);
  } catch (...) {
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
  const int rc = std::fclose(file_);
  file_ = nullptr;
  if (rc != 0) throw Error("cannot write '" + path_ + "': " + std::strerror(errno));
}

// ---- Reader ---------------------------------------------------------------------------------

Reader::Reader(const std::string& path) : path_(path) {
  file_ = std::fopen(path.c_str(), "rb");
  if (file_ == nullptr) fail(std::string("cannot open: ") + std::strerror(errno));
  if (std::fseek(file_, 0, SEEK_END) != 0) fail(std::string("cannot read: ") + std::strerror(errno));
  const long end = std::ftell(file_);
  if (end < 0) fail(std::string("cannot read: ") + std::strerror(errno));
  size_ = static_cast<uint64_t>(end);
  if (size_ < kMagic.size() || read_at(0, kMagic.size()) != kMagic) {
    fail("not an MCAP file (it does not start with the MCAP magic)");
  }
  const uint64_t minimum = 2 * kMagic.size() + kFooterRecord;
  if (size_ < minimum || read_at(size_ - kMagic.size(), kMagic.size()) != kMagic) {
    fail("truncated: no MCAP magic at the end (the recording did not finish, or the file was cut)");
  }
  const uint64_t footer_at = size_ - kMagic.size() - kFooterRecord;
  const std::string footer = read_at(footer_at, kFooterRecord);
  Cursor f(footer);
  if (f.get<uint8_t>() != kFooter || f.get<uint64_t>() != kFooterContent) fail("no footer record before the end magic");
  const auto summary_start = f.get<uint64_t>();
  const auto summary_offset_start = f.get<uint64_t>();
  const auto summary_crc = f.get<uint32_t>();
  if (summary_start == 0) fail("no summary section (the file has no index)");
  if (summary_start < kMagic.size() || summary_start > footer_at ||
      (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at))) {
    fail("the footer points outside the file");
  }
  // Header.
  try {
    const std::string prefix = read_at(kMagic.size(), kRecordPrefix);
    Cursor p(prefix);
    if (p.get<uint8_t>() != kHeader) fail("no header record after the start magic");
    const auto length = p.get<uint64_t>();
    if (length > summary_start) fail("the header record is longer than the file");
    const std::string content = read_at(kMagic.size() + kRecordPrefix, length);
    Cursor h(content);
    profile_ = h.string();
    library_ = h.string();
  } catch (const Truncated&) {
    fail("malformed header record");
  }
  // Summary.
  const std::string summary = read_at(summary_start, footer_at - summary_start);
  if (summary_crc != 0) {
    const uint32_t crc = crc32(std::string_view(footer).substr(0, kRecordPrefix + 16), crc32(summary));
    if (crc != summary_crc) fail("the summary section's CRC does not match (the file is corrupt)");
  }
  const uint64_t summary_end = (summary_offset_start != 0 ? summary_offset_start : footer_at) - summary_start;
  Cursor s(std::string_view(summary).substr(0, summary_end));
  try {
    while (!s.done()) {
      const auto opcode = s.get<uint8_t>();
      const auto length = s.get<uint64_t>();
      Cursor r(s.bytes(length));
      switch (opcode) {
        case kSchema: {
          Schema schema;
          schema.id = r.get<uint16_t>();
          schema.name = r.string();
          schema.encoding = r.string();
          schema.data = r.string();
          schemas_[schema.id] = std::move(schema);
          break;
        }
        case kChannel: {
          Channel ch;
          ch.id = r.get<uint16_t>();
          ch.schema_id = r.get<uint16_t>();
          ch.topic = r.string();
          ch.message_encoding = r.string();
          ch.metadata = r.string_map();
          channels_[ch.id] = std::move(ch);
          break;
        }
        case kStatistics:
          stats_.message_count = r.get<uint64_t>();
          stats_.schema_count = r.get<uint16_t>();
          stats_.channel_count = r.get<uint32_t>();
          stats_.attachment_count = r.get<uint32_t>();
          stats_.metadata_count = r.get<uint32_t>();
          stats_.chunk_count = r.get<uint32_t>();
          stats_.message_start_time = r.get<uint64_t>();
          stats_.message_end_time = r.get<uint64_t>();
          stats_.channel_message_counts = r.u16_u64_map();
          have_statistics_ = true;
          break;
        case kChunkIndex: {
          ChunkIndex ci;
          ci.message_start_time = r.get<uint64_t>();
          ci.message_end_time = r.get<uint64_t>();
          ci.chunk_start_offset = r.get<uint64_t>();
          ci.chunk_length = r.get<uint64_t>();
          ci.message_index_offsets = r.u16_u64_map();
          ci.message_index_length = r.get<uint64_t>();
          ci.compression = r.string();
          ci.compressed_size = r.get<uint64_t>();
          ci.uncompressed_size = r.get<uint64_t>();
          if (ci.chunk_start_offset < kMagic.size() || ci.chunk_length > summary_start ||
              ci.chunk_start_offset > summary_start - ci.chunk_length) {
            fail("a chunk index points outside the data section");
          }
          chunk_indexes_.push_back(std::move(ci));
          break;
        }
        default:
          break;  // other summary records (attachment and metadata indexes) are not used
      }
    }
  } catch (const Truncated&) {
    fail("malformed record in the summary section at offset " + std::to_string(summary_start + s.position()));
  }
  if (!have_statistics_) fail("no statistics record in the summary section");
  for (const auto& [id, ch] : channels_) {
    if (ch.schema_id != 0 && schemas_.count(ch.schema_id) == 0) {
      fail("channel " + std::to_string(id) + " ('" + ch.topic + "') names schema " + std::to_string(ch.schema_id) +
           ", which the summary does not have");
    }
  }
  std::sort(chunk_indexes_.begin(), chunk_indexes_.end(),
            [](const ChunkIndex& a, const ChunkIndex& b) { return a.chunk_start_offset < b.chunk_start_offset; });
}

Reader::~Reader() {
  if (file_ != nullptr) std::fclose(file_);
}

void Reader::fail(const std::string& what) const { throw FormatError(path_ + ": " + what); }

std::string Reader::read_at(uint64_t offset, uint64_t size) const {
  if (offset > size_ || size > size_ - offset) fail("a record runs past the end of the file");
  std::string out(size, '\0');
  if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0 || std::fread(out.data(), 1, size, file_) != size) {
    fail(std::string("cannot read: ") + std::strerror(errno));
  }
  return out;
}

void Reader::read_messages(const std::function<bool(const Message&)>& on_message) const {
  for (const ChunkIndex& ci : chunk_indexes_) {
    const std::string chunk = read_at(ci.chunk_start_offset, ci.chunk_length);
    const std::string where = "the chunk at offset " + std::to_string(ci.chunk_start_offset);
    try {
      Cursor c(chunk);
      if (c.get<uint8_t>() != kChunk) fail(where + " is not a chunk record");
      Cursor body(c.bytes(c.get<uint64_t>()));
      body.get<uint64_t>();  // message start time
      body.get<uint64_t>();  // message end time
      const auto uncompressed_size = body.get<uint64_t>();
      const auto crc = body.get<uint32_t>();
      const std::string compression = body.string();
      if (!compression.empty()) fail(where + " is compressed with '" + compression + "', which tabv does not read");
      const std::string_view records = body.bytes(body.get<uint64_t>());
      if (records.size() != uncompressed_size) fail(where + " has a wrong uncompressed size");
      if (crc != 0 && crc32(records) != crc) fail(where + " does not match its CRC (the file is corrupt)");
      Cursor r(records);
      while (!r.done()) {
        const auto opcode = r.get<uint8_t>();
        Cursor rec(r.bytes(r.get<uint64_t>()));
        if (opcode != kMessage) continue;
        Message m;
        m.channel_id = rec.get<uint16_t>();
        m.sequence = rec.get<uint32_t>();
        m.log_time = rec.get<uint64_t>();
        m.publish_time = rec.get<uint64_t>();
        m.data = rec.rest();
        if (!on_message(m)) return;
      }
    } catch (const Truncated&) {
      fail(where + " has a malformed record");
    }
  }
}

}  // namespace tabv::introspect::mcap
