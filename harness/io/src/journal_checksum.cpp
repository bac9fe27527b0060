#include "geoloc/harness/io/journal_checksum.h"

#include <zlib.h>

#include <cstdio>

namespace geoloc::harness {

std::string Crc32Hex(const std::string& text) {
  const uLong crc =
      crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08lx", static_cast<unsigned long>(crc));
  return buf;
}

}  // namespace geoloc::harness
