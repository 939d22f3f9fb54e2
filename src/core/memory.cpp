#include "core/memory.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace penumbra {

namespace {
std::atomic<uint64_t> g_memoryLimit{0};
}

uint64_t residentBytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long size = 0, resident = 0;
  const int n = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  if (n != 2) return 0;
  const long page = sysconf(_SC_PAGESIZE);
  return static_cast<uint64_t>(resident) * static_cast<uint64_t>(page > 0 ? page : 4096);
}

std::optional<uint64_t> parseByteSize(const std::string& text) {
  size_t i = 0;
  const size_t n = text.size();
  std::string number;
  while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) number += text[i++];
  if (i < n && text[i] == '.') {
    number += text[i++];
    const size_t start = i;
    while (i < n && std::isdigit(static_cast<unsigned char>(text[i]))) number += text[i++];
    if (i == start) return std::nullopt;
  }
  if (number.empty() || number[0] == '.') return std::nullopt;
  double scale = 1;
  if (i < n) {
    switch (std::toupper(static_cast<unsigned char>(text[i]))) {
      case 'K': scale = 1024.0; break;
      case 'M': scale = 1024.0 * 1024; break;
      case 'G': scale = 1024.0 * 1024 * 1024; break;
      case 'T': scale = 1024.0 * 1024 * 1024 * 1024; break;
      case 'B': scale = 1; --i; break;  // "B" alone: bytes
      default: return std::nullopt;
    }
    ++i;
    const std::string rest = text.substr(i);
    if (!(rest.empty() || rest == "B" || rest == "b" || ((rest == "iB" || rest == "ib") && scale > 1)))
      return std::nullopt;
  }
  const double bytes = std::strtod(number.c_str(), nullptr) * scale;
  if (!std::isfinite(bytes) || bytes < 1 || bytes > std::ldexp(1.0, 60)) return std::nullopt;
  return static_cast<uint64_t>(bytes);
}

void setMemoryLimitBytes(uint64_t bytes) { g_memoryLimit.store(bytes); }
uint64_t memoryLimitBytes() { return g_memoryLimit.load(); }

}  // namespace penumbra
