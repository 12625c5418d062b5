#include "utf8_field.h"

#include <algorithm>
#include <cstdint>
#include <cstring>

#include "cslf/error.h"

namespace cslf {

void writeName(std::byte* out, std::size_t size, const std::string& text, const char* field) {
    if (text.size() >= size || text.find('\0') != std::string::npos) {
        throw Error(std::string("light field file: ") + field + " '" + text + "' is longer than " +
                    std::to_string(size - 1) + " bytes of UTF-8");
    }
    std::memcpy(out, text.data(), text.size());
}

bool validUtf8(const std::string& s) {
    for (std::size_t k = 0; k < s.size();) {
        const auto b = static_cast<unsigned char>(s[k]);
        const std::size_t n = b < 0x80         ? 1
                              : (b >> 5) == 6  ? 2
                              : (b >> 4) == 14 ? 3
                              : (b >> 3) == 30 ? 4
                                               : 0;
        if (n == 0 || k + n > s.size()) return false;
        std::uint32_t cp = n == 1 ? b : b & (0x7Fu >> n);
        for (std::size_t i = 1; i < n; ++i) {
            const auto c = static_cast<unsigned char>(s[k + i]);
            if ((c >> 6) != 2) return false;
            cp = (cp << 6) | (c & 0x3Fu);
        }
        const std::uint32_t least[5] = {0, 0, 0x80, 0x800, 0x10000};
        if (cp < least[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
        k += n;
    }
    return true;
}

std::string readName(std::span<const std::byte> in, std::size_t at, std::size_t size,
                     const std::string& name, const char* field) {
    const char* p = reinterpret_cast<const char*>(in.data() + at);
    const std::size_t length = std::find(p, p + size, '\0') - p;
    if (length == size) throw Error(name + ": " + field + " is not NUL-terminated");
    if (std::any_of(p + length, p + size, [](char c) { return c != '\0'; })) {
        throw Error(name + ": " + field + " has bytes after its terminating NUL");
    }
    std::string text(p, length);
    if (!validUtf8(text)) throw Error(name + ": " + field + " is not UTF-8");
    return text;
}

}  // namespace cslf
