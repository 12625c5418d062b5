// Little-endian fixed-width fields at byte offsets: how the .cslf header and its sections
// are written and read (docs/format.md), independent of the host's byte order.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>

namespace cslf {

class FieldWriter {
public:
    explicit FieldWriter(std::byte* p) : p_(p) {}
    void u16(std::size_t at, std::uint16_t v) {
        p_[at] = std::byte(v & 0xffu);
        p_[at + 1] = std::byte(v >> 8);
    }
    void u32(std::size_t at, std::uint32_t v) {
        for (int k = 0; k < 4; ++k) p_[at + k] = std::byte((v >> (8 * k)) & 0xffu);
    }
    void u64(std::size_t at, std::uint64_t v) {
        for (int k = 0; k < 8; ++k) p_[at + k] = std::byte((v >> (8 * k)) & 0xffu);
    }
    void f64(std::size_t at, double v) { u64(at, std::bit_cast<std::uint64_t>(v)); }
    void f32(std::size_t at, float v) { u32(at, std::bit_cast<std::uint32_t>(v)); }
    // By the field's type (file_header.h's field table).
    void put(std::size_t at, std::uint16_t v) { u16(at, v); }
    void put(std::size_t at, std::uint32_t v) { u32(at, v); }
    void put(std::size_t at, std::uint64_t v) { u64(at, v); }
    void put(std::size_t at, double v) { f64(at, v); }
    void put(std::size_t at, float v) { f32(at, v); }

private:
    std::byte* p_;
};

class FieldReader {
public:
    explicit FieldReader(const std::byte* p) : p_(p) {}
    std::uint16_t u16(std::size_t at) const {
        return std::uint16_t(std::uint16_t(p_[at]) | (std::uint16_t(p_[at + 1]) << 8));
    }
    std::uint32_t u32(std::size_t at) const {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) v |= std::uint32_t(p_[at + k]) << (8 * k);
        return v;
    }
    std::uint64_t u64(std::size_t at) const {
        std::uint64_t v = 0;
        for (int k = 0; k < 8; ++k) v |= std::uint64_t(p_[at + k]) << (8 * k);
        return v;
    }
    double f64(std::size_t at) const { return std::bit_cast<double>(u64(at)); }
    float f32(std::size_t at) const { return std::bit_cast<float>(u32(at)); }
    void get(std::size_t at, std::uint16_t& v) const { v = u16(at); }
    void get(std::size_t at, std::uint32_t& v) const { v = u32(at); }
    void get(std::size_t at, std::uint64_t& v) const { v = u64(at); }
    void get(std::size_t at, double& v) const { v = f64(at); }
    void get(std::size_t at, float& v) const { v = f32(at); }

private:
    const std::byte* p_;
};

}  // namespace cslf
