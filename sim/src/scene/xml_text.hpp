#pragma once
// Checks on XML text before TinyXML parses it (our own reads and urdfdom's). TinyXML 2.6 trusts its UTF-8
// lead bytes: a byte such as 0xFF makes it step past the end of the text (found by the urdf_object fuzz target).
// XML text must be well-formed UTF-8 anyway (XML 1.0, section 4.3.3), so such a file is rejected, not parsed.

#include <optional>
#include <string>
#include <string_view>

namespace graspbench::sim::detail {

/// Where `text` stops being XML text: the first byte that is not part of well-formed UTF-8 (RFC 3629: no
/// overlong forms, no surrogates, nothing above U+10FFFF), or a NUL byte.
struct XmlTextProblem {
  int line = 1;    ///< 1-based
  int column = 1;  ///< 1-based, in characters
  std::string message;
};
std::optional<XmlTextProblem> findXmlTextProblem(std::string_view text);

}  // namespace graspbench::sim::detail
