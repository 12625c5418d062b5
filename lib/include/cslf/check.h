// Invariant checks, for programmer errors only: input from users and files never reaches them
// (that throws cslf::Error with a message naming the file). A failed check prints its file and
// line, the expression and, for the comparisons, both values, then aborts.
//   CSLF_CHECK(cond), CSLF_CHECK_EQ/NE/LT/LE/GT/GE(a, b): always on; each operand is
//   evaluated once.
//   CSLF_DCHECK...: the same in debug builds; with NDEBUG (Release) compiled but never run,
//   for checks in loops where their cost would show.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <type_traits>

namespace cslf::check_detail {

[[noreturn]] inline void fail(const char* file, int line, const std::string& what) {
    std::fprintf(stderr, "%s:%d: check failed: %s\n", file, line, what.c_str());
    std::fflush(stderr);
    std::abort();
}

template <class T>
std::string toString(const T& v) {
    std::ostringstream s;
    if constexpr (std::is_integral_v<T> && sizeof(T) == 1) {
        s << int(v);  // a number, not a character
    } else {
        s << v;
    }
    return s.str();
}

// "a op b with a = 3, b = 4"
template <class A, class B>
[[noreturn]] void failCompare(const char* file, int line, const char* expression, const char* a,
                              const A& va, const char* b, const B& vb) {
    std::string what = expression;
    what.append(" with ").append(a).append(" = ").append(toString(va));
    what.append(", ").append(b).append(" = ").append(toString(vb));
    fail(file, line, what);
}

}  // namespace cslf::check_detail

#define CSLF_CHECK(cond)                                                    \
    do {                                                                    \
        if (!(cond)) ::cslf::check_detail::fail(__FILE__, __LINE__, #cond); \
    } while (false)

#define CSLF_CHECK_OP_(a, b, op)                                                         \
    do {                                                                                 \
        const auto& cslf_check_a_ = (a);                                                 \
        const auto& cslf_check_b_ = (b);                                                 \
        if (!(cslf_check_a_ op cslf_check_b_)) {                                         \
            ::cslf::check_detail::failCompare(__FILE__, __LINE__, #a " " #op " " #b, #a, \
                                              cslf_check_a_, #b, cslf_check_b_);         \
        }                                                                                \
    } while (false)

#define CSLF_CHECK_EQ(a, b) CSLF_CHECK_OP_(a, b, ==)
#define CSLF_CHECK_NE(a, b) CSLF_CHECK_OP_(a, b, !=)
#define CSLF_CHECK_LT(a, b) CSLF_CHECK_OP_(a, b, <)
#define CSLF_CHECK_LE(a, b) CSLF_CHECK_OP_(a, b, <=)
#define CSLF_CHECK_GT(a, b) CSLF_CHECK_OP_(a, b, >)
#define CSLF_CHECK_GE(a, b) CSLF_CHECK_OP_(a, b, >=)

#ifdef NDEBUG
// Compiled (so they keep compiling) but never evaluated.
#define CSLF_DCHECK_OFF_(check) \
    do {                        \
        if (false) check;       \
    } while (false)
#define CSLF_DCHECK(cond) CSLF_DCHECK_OFF_(CSLF_CHECK(cond))
#define CSLF_DCHECK_EQ(a, b) CSLF_DCHECK_OFF_(CSLF_CHECK_EQ(a, b))
#define CSLF_DCHECK_NE(a, b) CSLF_DCHECK_OFF_(CSLF_CHECK_NE(a, b))
#define CSLF_DCHECK_LT(a, b) CSLF_DCHECK_OFF_(CSLF_CHECK_LT(a, b))
#define CSLF_DCHECK_LE(a, b) CSLF_DCHECK_OFF_(CSLF_CHECK_LE(a, b))
#define CSLF_DCHECK_GT(a, b) CSLF_DCHECK_OFF_(CSLF_CHECK_GT(a, b))
#define CSLF_DCHECK_GE(a, b) CSLF_DCHECK_OFF_(CSLF_CHECK_GE(a, b))
#else
#define CSLF_DCHECK(cond) CSLF_CHECK(cond)
#define CSLF_DCHECK_EQ(a, b) CSLF_CHECK_EQ(a, b)
#define CSLF_DCHECK_NE(a, b) CSLF_CHECK_NE(a, b)
#define CSLF_DCHECK_LT(a, b) CSLF_CHECK_LT(a, b)
#define CSLF_DCHECK_LE(a, b) CSLF_CHECK_LE(a, b)
#define CSLF_DCHECK_GT(a, b) CSLF_CHECK_GT(a, b)
#define CSLF_DCHECK_GE(a, b) CSLF_CHECK_GE(a, b)
#endif
