#include "engine/checkpoint.hpp"

#include <cstring>
#include <fstream>
#include <iterator>

#include <fmt/format.h>
#include <zlib.h>

#include "engine/atomic_file.hpp"

namespace riser {
namespace {

constexpr char kMagic[8] = {'R', 'I', 'S', 'E', 'R', 'C', 'K', 'P'};
constexpr std::uint32_t kByteOrderMark = 0x01020304;
constexpr std::size_t kHeaderBytes = 8 + 4 + 4 + 8 + 4;

std::uint32_t crc32_of(std::string_view bytes) {
  // zlib's crc32 takes a uInt length: feed it in chunks.
  uLong crc = crc32(0L, Z_NULL, 0);
  for (std::size_t pos = 0; pos < bytes.size(); pos += 1u << 30) {
    const std::size_t n = std::min<std::size_t>(bytes.size() - pos, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + pos), static_cast<uInt>(n));
  }
  return static_cast<std::uint32_t>(crc);
}

}  // namespace

void write_checkpoint_file(const std::filesystem::path& path, const std::string& payload) {
  ByteWriter header;
  for (char c : kMagic) header.put(c);
  header.put(kCheckpointVersion);
  header.put(kByteOrderMark);
  header.put<std::uint64_t>(payload.size());
  header.put(crc32_of(payload));
  write_file_atomically(path, header.bytes() + payload);
}

std::string read_checkpoint_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(fmt::format("{}: cannot open the checkpoint", path.string()));
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return checkpoint_payload_of(bytes, path.string());
}

std::string checkpoint_payload_of(std::string_view bytes, const std::string& name) {
  auto fail = [&](const std::string& why) -> CheckpointError {
    return CheckpointError(fmt::format("{}: {}", name, why));
  };
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw fail("not a RiserLab checkpoint (it does not start with RISERCKP)");
  if (bytes.size() < kHeaderBytes)
    throw fail(fmt::format("truncated: {} bytes, shorter than the {}-byte header", bytes.size(), kHeaderBytes));
  ByteReader r(bytes.substr(8));
  const auto version = r.get<std::uint32_t>("the format version");
  const auto mark = r.get<std::uint32_t>("the byte-order mark");
  const auto length = r.get<std::uint64_t>("the payload length");
  const auto crc = r.get<std::uint32_t>("the checksum");
  if (version != kCheckpointVersion)
    throw fail(fmt::format("checkpoint format version {}, but this riser reads version {}; resume it with "
                           "the RiserLab release that wrote it",
                           version, kCheckpointVersion));
  if (mark != kByteOrderMark) throw fail("written on a machine with another byte order");
  const std::size_t have = bytes.size() - kHeaderBytes;
  if (length != have)
    throw fail(fmt::format("truncated or padded: the header announces {} bytes of data, the file holds {}",
                           length, have));
  std::string payload(bytes.substr(kHeaderBytes));
  if (crc32_of(payload) != crc) throw fail("corrupted: the checksum does not match the data");
  return payload;
}

void save_scene_source(ByteWriter& w, const CheckpointScene& s) {
  w.tag("scene");
  w.put_string(s.source);
  w.put_string(s.text);
  w.put<std::uint64_t>(s.overrides.size());
  for (const auto& o : s.overrides) w.put_string(o);
}

CheckpointScene load_scene_source(ByteReader& r) {
  r.expect_tag("scene");
  CheckpointScene s;
  s.source = r.get_string("the scene file name");
  s.text = r.get_string("the scene text");
  const auto n = r.get<std::uint64_t>("the number of overrides");
  for (std::uint64_t k = 0; k < n; ++k) s.overrides.push_back(r.get_string("an override"));
  return s;
}

}  // namespace riser
