// Fuzz target of the checkpoint reader. Random bytes never pass the checksum, so the last 8
// bytes are first overwritten with the right one: the parser behind the check is what is tested.
// A defect must be refused with a CheckpointError and nothing else; what decodes must encode to
// bytes that decode to the same checkpoint, and the particle store is restored from it.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "meniscus/io/checkpoint.hpp"
#include "meniscus/io/store_checkpoint.hpp"

namespace {

constexpr const char* kSource = "<fuzz>";
constexpr int kBodies = 2;  // body indices 0 and 1 are valid, others refused

bool same(const meniscus::Checkpoint& a, const meniscus::Checkpoint& b) {
  if (a.header != b.header || a.fields.size() != b.fields.size()) return false;
  for (std::size_t k = 0; k < a.fields.size(); ++k) {
    const meniscus::CheckpointField& f = a.fields[k];
    const meniscus::CheckpointField& g = b.fields[k];
    if (f.name != g.name || f.element_bytes != g.element_bytes || f.count != g.count ||
        f.bytes != g.bytes) {
      return false;
    }
  }
  return true;
}

template <int Dim>
void restore(const meniscus::Checkpoint& c) {
  try {
    const auto store = meniscus::restore_store_fields<Dim>(c, kSource, kBodies);
    if (store.owned > store.size()) std::abort();
  } catch (const meniscus::CheckpointError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  if (size >= 8) {
    const std::uint64_t sum = meniscus::checkpoint_checksum(std::string_view(bytes).substr(0, size - 8));
    for (std::size_t b = 0; b < 8; ++b) bytes[size - 8 + b] = static_cast<char>(sum >> (8 * b) & 0xff);
  }
  meniscus::Checkpoint c;
  try {
    c = meniscus::decode_checkpoint(bytes, kSource);
  } catch (const meniscus::CheckpointError&) {
    return 0;
  }
  try {
    if (!same(meniscus::decode_checkpoint(meniscus::encode_checkpoint(c), kSource), c)) {
      std::fprintf(stderr, "round trip: the re-encoded checkpoint decodes different\n");
      std::abort();
    }
  } catch (const meniscus::CheckpointError& e) {
    std::fprintf(stderr, "round trip: the re-encoded checkpoint is refused: %s\n", e.what());
    std::abort();
  }
  restore<2>(c);
  restore<3>(c);
  return 0;
}
