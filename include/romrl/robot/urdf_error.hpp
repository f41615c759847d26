#pragma once
// The error a URDF description raises when it cannot be turned into a model: the
// message names the file, the offending element and, where known, the line.
#include <stdexcept>
#include <string>

namespace romrl {

class UrdfError : public std::runtime_error {
 public:
  UrdfError(std::string file, std::string element, const std::string& what)
      : std::runtime_error(file + ": " + (element.empty() ? std::string() : element + ": ") + what),
        file_(std::move(file)),
        element_(std::move(element)) {}
  const std::string& file() const noexcept { return file_; }
  const std::string& element() const noexcept { return element_; }  // e.g. "joint [toe_left]"

 private:
  std::string file_;
  std::string element_;
};

}  // namespace romrl
