// CRC-32C (Castagnoli), as TFRecord files need it, and TensorFlow's masked form.
#pragma once

#include <cstddef>
#include <cstdint>

namespace sam::learner {

std::uint32_t Crc32c(const void* data, std::size_t size);
// Continues `crc` (a Crc32c result; 0 for none yet) over more bytes:
// Crc32cExtend(Crc32c(a), b) == Crc32c(a + b).
std::uint32_t Crc32cExtend(std::uint32_t crc, const void* data, std::size_t size);
// ((crc >> 15) | (crc << 17)) + 0xa282ead8
std::uint32_t MaskedCrc32c(const void* data, std::size_t size);

}  // namespace sam::learner
