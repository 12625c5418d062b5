#include "cslf/atomic_file.h"

#include <fstream>
#include <string>

#include <unistd.h>

#include "cslf/error.h"

namespace cslf {

void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write) {
    // Keep the extension last: image writers choose the format from it.
    std::filesystem::path temp = target;
    std::string name = ".";
    name += target.stem().string();
    name += ".tmp" + std::to_string(::getpid());
    name += target.extension().string();
    temp.replace_filename(name);
    try {
        write(temp);
        std::filesystem::rename(temp, target);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(temp, ignored);
        throw;
    }
}

void writeFileAtomically(const std::filesystem::path& target, std::string_view contents) {
    writeAtomically(target, [&](const std::filesystem::path& temp) {
        std::ofstream out(temp, std::ios::binary);
        out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
        out.close();
        if (!out) throw Error(target.string() + ": cannot write file");
    });
}

}  // namespace cslf
