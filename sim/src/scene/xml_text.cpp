#include "xml_text.hpp"

#include <cstdio>

namespace graspbench::sim::detail {
namespace {

std::string hexByte(unsigned char b) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", b);
  return buf;
}

/// Length of the well-formed UTF-8 sequence starting at `i`, or 0.
size_t sequenceLength(std::string_view text, size_t i) {
  const auto at = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = at(i);
  if (lead < 0x80) return 1;
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
  if (lead >= 0xC2 && lead <= 0xDF)
    n = 2;
  else if (lead == 0xE0)
    n = 3, lo = 0xA0;
  else if (lead == 0xED)
    n = 3, hi = 0x9F;  // no UTF-16 surrogates
  else if (lead >= 0xE1 && lead <= 0xEF)
    n = 3;
  else if (lead == 0xF0)
    n = 4, lo = 0x90;
  else if (lead == 0xF4)
    n = 4, hi = 0x8F;  // nothing above U+10FFFF
  else if (lead >= 0xF1 && lead <= 0xF3)
    n = 4;
  else
    return 0;
  if (i + n > text.size()) return 0;
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  return n;
}

}  // namespace

std::optional<XmlTextProblem> findXmlTextProblem(std::string_view text) {
  int line = 1, column = 1;
  for (size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte == 0) return XmlTextProblem{line, column, "a NUL byte (XML text cannot hold one)"};
    const size_t n = sequenceLength(text, i);
    if (n == 0)
      return XmlTextProblem{line, column, "byte " + hexByte(byte) + " is not well-formed UTF-8 (XML files are UTF-8)"};
    if (byte == '\n')
      ++line, column = 1;
    else
      ++column;
    i += n;
  }
  return std::nullopt;
}

}  // namespace graspbench::sim::detail
