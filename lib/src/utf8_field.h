// NUL-padded UTF-8 text fields of the .cslf header (docs/format.md): at least one NUL, nothing
// but NULs after the first, well-formed UTF-8.
#pragma once

#include <cstddef>
#include <span>
#include <string>

namespace cslf {

// Writes `text` into the `size` bytes at `out` (already zero). Throws Error naming `field`
// when it does not fit with its NUL.
void writeName(std::byte* out, std::size_t size, const std::string& text, const char* field);
// Whether s is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool validUtf8(const std::string& s);
// The field of `size` bytes at `at` of `in`; throws Error naming the file and the field.
std::string readName(std::span<const std::byte> in, std::size_t at, std::size_t size,
                     const std::string& name, const char* field);

}  // namespace cslf
