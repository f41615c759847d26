#pragma once
// Reading and writing θ as CSV: finite numbers separated by commas, whitespace or newlines
// (the reference writes one value per line). Errors are returned, never thrown.
#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace romrl {

enum class ThetaFileStatus { Ok, CannotOpen, Malformed, Empty, WrongCount };

struct ThetaFile {
  ThetaFileStatus status = ThetaFileStatus::Empty;
  Eigen::VectorXd values;
  std::string message;  // what went wrong, with the line and the token
  bool ok() const noexcept { return status == ThetaFileStatus::Ok; }
};

// expectedSizes: the accepted counts (e.g. {90, 27}); empty accepts any non-zero count.
inline ThetaFile readThetaCsv(const std::string& path, const std::vector<int>& expectedSizes = {}) {
  ThetaFile out;
  std::ifstream in(path);
  if (!in) {
    out.status = ThetaFileStatus::CannotOpen;
    out.message = "cannot open '" + path + "'";
    return out;
  }
  std::vector<double> v;
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);  // comments
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    std::istringstream tokens(line);
    std::string tok;
    while (tokens >> tok) {
      char* end = nullptr;
      const double d = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') {
        out.status = ThetaFileStatus::Malformed;
        out.message = path + ":" + std::to_string(lineNo) + ": not a number: '" + tok + "'";
        return out;
      }
      // "nan", "inf" and numbers beyond the double range (ERANGE, ±HUGE_VAL) are no θ; a
      // number below it (ERANGE, a subnormal or 0) reads as strtod rounds it, so every
      // double writeThetaCsv writes reads back.
      if (!std::isfinite(d)) {
        out.status = ThetaFileStatus::Malformed;
        out.message = path + ":" + std::to_string(lineNo) + ": not a finite number: '" + tok + "'";
        return out;
      }
      v.push_back(d);
    }
  }
  if (v.empty()) {
    out.status = ThetaFileStatus::Empty;
    out.message = "'" + path + "' holds no numbers";
    return out;
  }
  if (!expectedSizes.empty()) {
    bool match = false;
    std::string list;
    for (int s : expectedSizes) {
      match = match || static_cast<int>(v.size()) == s;
      list += (list.empty() ? "" : " or ") + std::to_string(s);
    }
    if (!match) {
      out.status = ThetaFileStatus::WrongCount;
      out.message = "'" + path + "' holds " + std::to_string(v.size()) + " numbers, expected " + list;
      return out;
    }
  }
  out.values = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  out.status = ThetaFileStatus::Ok;
  return out;
}

// One value per line, full precision. Returns false if the file cannot be written.
inline bool writeThetaCsv(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& theta) {
  std::ofstream outf(path);
  if (!outf) return false;
  outf.precision(17);
  for (Eigen::Index i = 0; i < theta.size(); ++i) outf << theta[i] << '\n';
  return static_cast<bool>(outf);
}

}  // namespace romrl
