// User-facing errors: the message names the file and the problem; programs print it and exit 1.
#pragma once

#include <stdexcept>
#include <string>

namespace cslf {

class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace cslf
