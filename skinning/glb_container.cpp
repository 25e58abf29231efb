// The GLB container (glb_container.h): the 12-byte header, then the JSON and BIN chunks, each with
// an 8-byte chunk header, all lengths little-endian.
#include "skinning/glb_container.h"

#include <cstdint>
#include <cstring>
#include <string>

#include "framework/error.h"
#include "framework/json_file.h"

namespace autorig::gltf_detail {

void BinaryChunk::write(StagedFile& out) const {
  static const unsigned char zeros[kViewAlignment] = {};
  std::size_t at = 0;
  for (const Piece& piece : pieces_) {
    if (piece.offset > at) out.write(zeros, piece.offset - at);
    const unsigned char* data = piece.owned >= 0 ? owned_[piece.owned].data() : piece.data;
    out.write(data, piece.size);
    at = piece.offset + piece.size;
  }
  out.write(zeros, ((at + 3) & ~std::size_t{3}) - at);
}

namespace {

void put_u32(unsigned char* out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<unsigned char>(v >> (8 * i));
}

}  // namespace

void write_glb(StagedFile& file, const json& document, const BinaryChunk& bin) {
  std::string text = json_text(document, -1);
  text.append((4 - text.size() % 4) % 4, ' ');
  const std::uint64_t bin_padded = (static_cast<std::uint64_t>(bin.size()) + 3) & ~std::uint64_t{3};
  const std::uint64_t total = 12 + 8 + text.size() + (bin.size() ? 8 + bin_padded : 0);
  if (total > 0xFFFFFFFFull)
    throw OutputError(file.path(), "", "the GLB would be larger than 4 GB");
  unsigned char header[20];
  std::memcpy(header, "glTF", 4);
  put_u32(header + 4, 2);
  put_u32(header + 8, static_cast<std::uint32_t>(total));
  put_u32(header + 12, static_cast<std::uint32_t>(text.size()));
  put_u32(header + 16, 0x4E4F534Au);  // "JSON"
  file.write(header, sizeof header);
  file.write(text);
  if (bin.size()) {
    unsigned char chunk[8];
    put_u32(chunk, static_cast<std::uint32_t>(bin_padded));
    put_u32(chunk + 4, 0x004E4942u);  // "BIN\0"
    file.write(chunk, sizeof chunk);
    bin.write(file);
  }
  file.close();
}

}  // namespace autorig::gltf_detail
