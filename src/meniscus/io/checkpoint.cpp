#include "meniscus/io/checkpoint.hpp"

#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <type_traits>

namespace meniscus {
namespace {

// Far above any real header (a resolved case and a few thousand frame entries are < 1 MB), and
// small enough that a corrupt length is refused before it is allocated.
constexpr std::uint64_t kMaxHeaderBytes = std::uint64_t{1} << 28;
constexpr std::size_t kMaxFieldName = 256;
constexpr std::uint32_t kMaxElementBytes = 1024;

template <class T>
void put(std::string& out, T value) {
  static_assert(std::is_integral_v<T>);
  for (std::size_t b = 0; b < sizeof(T); ++b) {
    out.push_back(static_cast<char>(static_cast<std::uint64_t>(value) >> (8 * b) & 0xff));
  }
}

// Reads the bytes in order; every read checks what is left first.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& source) : bytes_(bytes), source_(source) {}

  template <class T>
  T get(const char* what) {
    need(sizeof(T), what);
    std::uint64_t v = 0;
    for (std::size_t b = 0; b < sizeof(T); ++b) {
      v |= std::uint64_t{static_cast<unsigned char>(bytes_[at_ + b])} << (8 * b);
    }
    at_ += sizeof(T);
    return static_cast<T>(v);
  }

  std::string_view take(std::uint64_t n, const char* what) {
    need(n, what);
    const std::string_view out = bytes_.substr(at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return out;
  }

  std::size_t left() const { return bytes_.size() - at_; }

  [[noreturn]] void fail(const std::string& reason) const { throw CheckpointError(source_, reason); }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > left()) {
      fail(fmt::format("truncated: {} needs {} bytes at offset {}, {} left", what, n, at_, left()));
    }
  }

  std::string_view bytes_;
  const std::string& source_;
  std::size_t at_ = 0;
};

}  // namespace

const CheckpointField* Checkpoint::find(std::string_view name) const {
  for (const CheckpointField& f : fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::uint64_t checkpoint_checksum(std::string_view bytes) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // crc32 takes a uInt length: feed large buffers in pieces.
  const auto* data = reinterpret_cast<const Bytef*>(bytes.data());
  std::size_t left = bytes.size();
  while (left > 0) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(left, 1u << 30));
    crc = crc32(crc, data, n);
    data += n;
    left -= n;
  }
  return static_cast<std::uint64_t>(crc);
}

std::string encode_checkpoint(const Checkpoint& checkpoint) {
  const std::string header = checkpoint.header.dump();
  std::size_t size = kCheckpointMagic.size() + 4 + 8 + header.size() + 4 + 8;
  for (const CheckpointField& f : checkpoint.fields) size += 2 + f.name.size() + 4 + 8 + f.bytes.size();
  std::string out;
  out.reserve(size);
  out.append(kCheckpointMagic);
  put<std::uint32_t>(out, kCheckpointFormat);
  put<std::uint64_t>(out, header.size());
  out.append(header);
  put<std::uint32_t>(out, static_cast<std::uint32_t>(checkpoint.fields.size()));
  for (const CheckpointField& f : checkpoint.fields) {
    put<std::uint16_t>(out, static_cast<std::uint16_t>(f.name.size()));
    out.append(f.name);
    put<std::uint32_t>(out, f.element_bytes);
    put<std::uint64_t>(out, f.count);
    out.append(f.bytes);
  }
  put<std::uint64_t>(out, checkpoint_checksum(out));
  return out;
}

Checkpoint decode_checkpoint(std::string_view bytes, const std::string& source) {
  Reader r(bytes, source);
  if (bytes.size() < kCheckpointMagic.size() + 8 ||
      bytes.substr(0, kCheckpointMagic.size()) != kCheckpointMagic) {
    r.fail("not a Meniscus checkpoint (no magic line)");
  }
  // The checksum first: a damaged file is refused as damaged, not by whichever length it broke.
  const std::string_view body = bytes.substr(0, bytes.size() - 8);
  Reader tail(bytes.substr(bytes.size() - 8), source);
  const auto stored = tail.get<std::uint64_t>("checksum");
  const std::uint64_t actual = checkpoint_checksum(body);
  if (stored != actual) {
    r.fail(fmt::format("checksum mismatch (stored {:08x}, computed {:08x}): the file is corrupt or "
                       "truncated", stored, actual));
  }
  Reader in(body, source);
  in.take(kCheckpointMagic.size(), "magic");
  const auto format = in.get<std::uint32_t>("format version");
  if (format != kCheckpointFormat) {
    in.fail(fmt::format("format version {} is not the {} this build reads", format, kCheckpointFormat));
  }
  const auto header_bytes = in.get<std::uint64_t>("header length");
  if (header_bytes > kMaxHeaderBytes) in.fail(fmt::format("header length {} is implausible", header_bytes));
  const std::string_view header_text = in.take(header_bytes, "header");
  Checkpoint c;
  c.header = nlohmann::json::parse(header_text, nullptr, /*allow_exceptions=*/false);
  if (c.header.is_discarded() || !c.header.is_object()) in.fail("header is not a JSON object");
  const auto count = in.get<std::uint32_t>("field count");
  // Each field takes at least 14 bytes: a count beyond that is a lie, caught before reserve().
  if (count > in.left() / 14) in.fail(fmt::format("field count {} does not fit the file", count));
  c.fields.reserve(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    CheckpointField f;
    const auto name_bytes = in.get<std::uint16_t>("field name length");
    if (name_bytes == 0 || name_bytes > kMaxFieldName) in.fail(fmt::format("field {} has a bad name length", k));
    f.name = std::string(in.take(name_bytes, "field name"));
    f.element_bytes = in.get<std::uint32_t>("element size");
    f.count = in.get<std::uint64_t>("element count");
    if (f.element_bytes == 0 || f.element_bytes > kMaxElementBytes) {
      in.fail(fmt::format("field '{}' has element size {}", f.name, f.element_bytes));
    }
    if (f.count > in.left() / f.element_bytes) {
      in.fail(fmt::format("field '{}' claims {} elements of {} bytes, {} bytes left", f.name,
                          f.count, f.element_bytes, in.left()));
    }
    if (c.find(f.name) != nullptr) in.fail(fmt::format("field '{}' appears twice", f.name));
    f.bytes = std::string(in.take(f.count * f.element_bytes, "field data"));
    c.fields.push_back(std::move(f));
  }
  if (in.left() != 0) in.fail(fmt::format("{} unexpected bytes after the last field", in.left()));
  return c;
}

}  // namespace meniscus
