// The error every brdfkit reader and parser throws for bad input: it names the file and the
// place in it (a JSON key, a byte offset, a line), what was expected and what was found.
// The CLI turns it into a message on stderr and exit code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace brdfkit::core {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, const std::string& what)
      : std::runtime_error(file + ": " + (where.empty() ? "" : where + ": ") + what),
        file_(std::move(file)),
        where_(std::move(where)) {}
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

}  // namespace brdfkit::core
