// Internal to skinning/: the GLB container the glTF writers write (gltf_write_reskinned.cpp,
// gltf_write_skinned.cpp). BinaryChunk collects the binary chunk's pieces without copying the
// ones whose bytes outlive the write (the input's mapped buffers); write_glb streams the header,
// the JSON chunk and those pieces into a StagedFile (framework/file_io.h), so a failure leaves no
// file. A GLB is limited to 4 GB by its 32-bit lengths; write_glb refuses a larger one.
#pragma once

#include <cstddef>
#include <vector>

#include "framework/file_io.h"
#include "skinning/gltf_document.h"

namespace autorig::gltf_detail {

// Where each bufferView starts in the binary chunk: a 4-byte boundary, the largest component
// size, which is all the spec asks of an accessor's offset (16 would only add padding).
constexpr std::size_t kViewAlignment = 4;

// The GLB binary chunk under construction: pieces at kViewAlignment offsets, either borrowed
// (bytes that outlive the write) or owned.
class BinaryChunk {
 public:
  // Each returns the piece's offset in the chunk.
  std::size_t borrow(const unsigned char* data, std::size_t size) { return add({data, size, -1}); }
  std::size_t own(std::vector<unsigned char> bytes) {
    owned_.push_back(std::move(bytes));
    return add({nullptr, owned_.back().size(), static_cast<int>(owned_.size() - 1)});
  }
  std::size_t size() const { return size_; }
  std::size_t padded_size() const { return (size_ + 3) & ~std::size_t{3}; }  // as in the GLB

  // Writes every piece with its padding.
  void write(StagedFile& out) const;

 private:
  struct Piece {
    const unsigned char* data;
    std::size_t size;
    int owned;
    std::size_t offset = 0;
  };
  std::size_t add(Piece piece) {
    piece.offset = (size_ + kViewAlignment - 1) / kViewAlignment * kViewAlignment;
    size_ = piece.offset + piece.size;
    pieces_.push_back(piece);
    return piece.offset;
  }
  std::vector<Piece> pieces_;
  std::vector<std::vector<unsigned char>> owned_;
  std::size_t size_ = 0;
};

// Writes a GLB and closes `file` (the caller commits it): the header, the JSON chunk padded with
// spaces, the BIN chunk (when `bin` is not empty) padded with zeros. Throws OutputError when the
// file would pass 4 GB.
void write_glb(StagedFile& file, const json& document, const BinaryChunk& bin);

}  // namespace autorig::gltf_detail
