#pragma once
// The checks the URDF text passes before urdfdom parses it (detail::buildUrdfTree), and the
// scanning they share. Plain C++: no urdfdom, TinyXML or Simbody here.
//
// The text is scanned by hand, never with std::regex: libstdc++'s regex matcher recurses
// once per character a repetition consumes, so a long attribute value (tens of kB) overflows
// the stack.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "romrl/robot/urdf_error.hpp"

namespace romrl::detail::urdf_internal {

// Far more than any robot's description (Cassie's is 12 kB; meshes live in their own files).
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;

inline bool isWordChar(char c) noexcept {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
inline bool isSpace(char c) noexcept { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
inline std::size_t lineOf(const std::string& text, std::size_t pos) {
  return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
}

// At `pos` (just past an attribute's name): optional spaces, '=', optional spaces and a
// quoted value ending before `limit`. Sets the value's [begin, end) and returns true.
inline bool quotedValueAt(const std::string& text, std::size_t pos, std::size_t limit, std::size_t& begin,
                          std::size_t& end) {
  while (pos < limit && isSpace(text[pos])) ++pos;
  if (pos >= limit || text[pos] != '=') return false;
  ++pos;
  while (pos < limit && isSpace(text[pos])) ++pos;
  if (pos >= limit || (text[pos] != '"' && text[pos] != '\'')) return false;
  const char quote = text[pos];
  begin = pos + 1;
  end = text.find(quote, begin);
  return end != std::string::npos && end < limit;
}

// The element ("link [x]" / "joint [y]") whose start tag comes last before position pos of
// the text, "" if none.
inline std::string enclosingElement(const std::string& text, std::size_t pos) {
  std::string best;
  for (std::size_t lt = text.find('<'); lt != std::string::npos && lt < pos; lt = text.find('<', lt + 1)) {
    std::size_t k = lt + 1;
    std::string kind;
    for (const char* tag : {"link", "joint"}) {
      const std::size_t n = std::char_traits<char>::length(tag);
      if (text.compare(k, n, tag) == 0 && k + n < pos && isSpace(text[k + n])) kind = tag;
    }
    if (kind.empty()) continue;
    const std::size_t close = std::min(text.find('>', k), pos);
    for (k += kind.size(); k < close; ++k) {
      if (text.compare(k, 4, "name") != 0 || isWordChar(text[k - 1]) || (k + 4 < text.size() && isWordChar(text[k + 4])))
        continue;
      std::size_t b = 0, e = 0;
      if (quotedValueAt(text, k + 4, close, b, e)) {
        best = kind + " [" + text.substr(b, e - b) + "]";
        break;
      }
    }
  }
  return best;
}

// The numeric attributes of a URDF, and whether they give a pose or inertia (then a
// magnitude beyond kMaxMagnitude, SI units, describes no robot and overflows the dynamics).
struct NumericAttribute {
  const char* name;
  int count;        // numbers in the value
  bool bounded;     // |value| <= kMaxMagnitude
};
inline constexpr double kMaxMagnitude = 1e9;
inline constexpr NumericAttribute kNumericAttributes[] = {
    {"xyz", 3, true},     {"rpy", 3, true},       {"value", 1, true},    {"ixx", 1, true},
    {"ixy", 1, true},     {"ixz", 1, true},       {"iyy", 1, true},      {"iyz", 1, true},
    {"izz", 1, true},     {"lower", 1, false},    {"upper", 1, false},   {"effort", 1, false},
    {"velocity", 1, false}, {"damping", 1, false}, {"friction", 1, false}};

// Every numeric attribute must be complete, finite numbers (urdfdom silently accepts
// "0.0.045"), and a pose or inertia within kMaxMagnitude.
inline void checkNumbers(const std::string& file, const std::string& text) {
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    if (!isWordChar(text[i])) {
      ++i;
      continue;
    }
    const std::size_t w = i;
    while (i < n && isWordChar(text[i])) ++i;
    const NumericAttribute* attr = nullptr;
    for (const NumericAttribute& a : kNumericAttributes)
      if (text.compare(w, i - w, a.name) == 0) attr = &a;
    std::size_t b = 0, e = 0;
    if (!attr || !quotedValueAt(text, i, n, b, e)) continue;
    const std::string val = text.substr(b, e - b);
    std::istringstream tokens(val);
    std::string tok;
    int count = 0;
    std::string problem;
    while (tokens >> tok) {
      char* end = nullptr;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0') problem = std::string("is not ") + (attr->count == 3 ? "three numbers" : "a number");
      else if (!std::isfinite(v)) problem = "is not finite";
      else if (attr->bounded && !(std::abs(v) <= kMaxMagnitude)) problem = "is beyond 1e9 (SI units)";
      if (!problem.empty()) break;
      ++count;
    }
    if (problem.empty() && count != attr->count)
      problem = std::string("is not ") + (attr->count == 3 ? "three numbers" : "a number");
    if (!problem.empty())
      throw UrdfError(file, enclosingElement(text, w),
                      "line " + std::to_string(lineOf(text, w)) + ": attribute " + attr->name + "=\"" +
                          (val.size() > 80 ? val.substr(0, 80) + "…" : val) + "\" " + problem);
    i = e + 1;
  }
}

// --- the XML as TinyXML reads it -----------------------------------------------------
// urdfdom parses with TinyXML 2.6 (Debian 12: libtinyxml2.6.2v5). The scan below follows its
// parser (tinyxml.cpp, tinyxmlparser.cpp) where it decides what is an element and what an
// attribute's value is; where TinyXML would refuse the document it stops (urdfdom then
// reports the error). Where it cannot tell (the document's encoding, a byte-order mark) it
// takes both readings, so it sees every element and every joint edge TinyXML sees.

// TinyXML's names: a letter (or any byte >= 127) or '_', then those, digits, '-', '.', ':'.
inline bool xmlNameStart(char c) noexcept {
  const auto u = static_cast<unsigned char>(c);
  return u >= 127 || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
inline bool xmlNameChar(char c) noexcept {
  return xmlNameStart(c) || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == ':';
}
// TinyXML's white space, and in UTF-8 documents the byte-order marks it skips with it.
inline std::size_t skipXmlSpace(const std::string& t, std::size_t k) {
  while (k < t.size()) {
    const auto b = [&](std::size_t i) { return i < t.size() ? static_cast<unsigned char>(t[i]) : 0u; };
    if (isSpace(t[k])) ++k;
    else if (b(k) == 0xef && ((b(k + 1) == 0xbb && b(k + 2) == 0xbf) || (b(k + 1) == 0xbf && (b(k + 2) == 0xbe || b(k + 2) == 0xbf))))
      k += 3;
    else break;
  }
  return k;
}
inline bool startsWithNoCase(const std::string& t, std::size_t k, const char* s) {
  for (; *s; ++s, ++k)
    if (k >= t.size() || std::tolower(static_cast<unsigned char>(t[k])) != std::tolower(static_cast<unsigned char>(*s)))
      return false;
  return true;
}

// An attribute value with TinyXML's entities decoded: &amp; &lt; &gt; &quot; &apos;, &#N;
// and &#xN; (a code point as UTF-8, or as one byte in a document not declared UTF-8:
// `utf8` picks the reading); any other '&' stays.
inline std::string xmlDecoded(const std::string& s, bool utf8) {
  if (s.find('&') == std::string::npos) return s;
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    if (i + 2 < s.size() && s[i + 1] == '#') {
      const std::size_t semi = s.find(';', i);
      if (semi == std::string::npos) {  // TinyXML: an error
        out += s[i];
        continue;
      }
      const bool hex = s[i + 2] == 'x';
      std::uint64_t ucs = 0;
      for (std::size_t k = i + (hex ? 3 : 2); k < semi; ++k) {
        const char c = s[k];
        const int d = c >= '0' && c <= '9' ? c - '0' : hex && c >= 'a' && c <= 'f' ? c - 'a' + 10
                                                        : hex && c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
        ucs = ucs * (hex ? 16 : 10) + static_cast<std::uint64_t>(std::max(d, 0));
      }
      if (!utf8) out += static_cast<char>(ucs & 0xffu);
      else if (ucs < 0x80) out += static_cast<char>(ucs);
      else if (ucs < 0x800) {
        out += static_cast<char>(0xc0 | (ucs >> 6));
        out += static_cast<char>(0x80 | (ucs & 0x3f));
      } else if (ucs < 0x10000) {
        out += static_cast<char>(0xe0 | (ucs >> 12));
        out += static_cast<char>(0x80 | ((ucs >> 6) & 0x3f));
        out += static_cast<char>(0x80 | (ucs & 0x3f));
      } else if (ucs < 0x200000) {
        out += static_cast<char>(0xf0 | (ucs >> 18));
        out += static_cast<char>(0x80 | ((ucs >> 12) & 0x3f));
        out += static_cast<char>(0x80 | ((ucs >> 6) & 0x3f));
        out += static_cast<char>(0x80 | (ucs & 0x3f));
      }
      i = semi;
      continue;
    }
    bool named = false;
    for (const auto& [ref, c] : {std::pair{"&amp;", '&'}, std::pair{"&lt;", '<'}, std::pair{"&gt;", '>'},
                                 std::pair{"&quot;", '"'}, std::pair{"&apos;", '\''}})
      if (s.compare(i, std::char_traits<char>::length(ref), ref) == 0) {
        out += c;
        i += std::char_traits<char>::length(ref) - 1;
        named = true;
        break;
      }
    if (!named) out += s[i];
  }
  return out;
}

// One attribute at t[k] (name = "value", 'value' or value up to a space, '/' or '>');
// returns the position after it and the value's [b, e), or npos where TinyXML fails.
inline std::size_t readXmlAttribute(const std::string& t, std::size_t k, std::string& name, std::size_t& b,
                                    std::size_t& e) {
  const std::size_t n = t.size();
  if (k >= n || !xmlNameStart(t[k])) return std::string::npos;
  const std::size_t a = k;
  while (k < n && xmlNameChar(t[k])) ++k;
  name = t.substr(a, k - a);
  k = skipXmlSpace(t, k);
  if (k >= n || t[k] != '=') return std::string::npos;
  k = skipXmlSpace(t, k + 1);
  if (k >= n) return std::string::npos;
  if (t[k] == '"' || t[k] == '\'') {
    b = k + 1;
    e = t.find(t[k], b);
    return e == std::string::npos ? e : e + 1;
  }
  b = k;
  while (k < n && !isSpace(t[k]) && t[k] != '/' && t[k] != '>') {
    if (t[k] == '"' || t[k] == '\'') return std::string::npos;
    ++k;
  }
  e = k;
  return k;
}

// A start tag at t[pos] == '<' + a name: its name, the raw values of its attributes `name`
// and `link`, where it ends (past its '>') and whether it closes itself ("/>"). False where
// TinyXML fails.
struct StartTag {
  std::string name, nameAttr, linkAttr;
  bool hasLink = false;
  std::size_t end = 0;
  bool empty = false;
};
inline bool readStartTag(const std::string& t, std::size_t pos, StartTag& tag) {
  const std::size_t n = t.size();
  std::size_t k = pos + 1;
  while (k < n && xmlNameChar(t[k])) ++k;
  tag.name = t.substr(pos + 1, k - pos - 1);
  std::vector<std::string> seen;
  while (true) {
    k = skipXmlSpace(t, k);
    if (k >= n) return false;
    if (t[k] == '/') {
      tag.empty = true;
      tag.end = k + 2;
      return k + 1 < n && t[k + 1] == '>';
    }
    if (t[k] == '>') {
      tag.end = k + 1;
      return true;
    }
    std::string attr;
    std::size_t b = 0, e = 0;
    k = readXmlAttribute(t, k, attr, b, e);
    if (k == std::string::npos) return false;
    if (std::find(seen.begin(), seen.end(), attr) != seen.end()) return false;  // TinyXML: a duplicate
    seen.push_back(attr);
    if (attr == "name") tag.nameAttr = t.substr(b, e - b);
    if (attr == "link") {
      tag.linkAttr = t.substr(b, e - b);
      tag.hasLink = true;
    }
  }
}

// "<?xml …>": TinyXML reads version, encoding and standalone as attributes (a '>' inside
// their quotes does not end it), skips anything else to a space or '>'. npos: it fails.
inline std::size_t skipXmlDeclaration(const std::string& t, std::size_t k) {
  const std::size_t n = t.size();
  for (k += 5; k < n;) {
    if (t[k] == '>') return k + 1;
    k = skipXmlSpace(t, k);
    if (startsWithNoCase(t, k, "version") || startsWithNoCase(t, k, "encoding") || startsWithNoCase(t, k, "standalone")) {
      std::string name;
      std::size_t b = 0, e = 0;
      k = readXmlAttribute(t, k, name, b, e);
      if (k == std::string::npos) return k;
    } else {
      while (k < n && t[k] != '>' && !isSpace(t[k])) ++k;
    }
  }
  return std::string::npos;
}

// What urdfdom hands TinyXML and builds its link graph from, checked before it does:
//  - TinyXML parses nested elements recursively: a deep enough nesting overflows the stack
//    (a URDF nests 4 deep: robot, link, visual, geometry);
//  - urdfdom links every joint's parent and child with shared pointers before it looks for
//    the root, and frees nothing when the joints close a loop (child → … → itself): the
//    whole model leaks. Every <joint> element's <parent link> and <child link> give edges
//    here (a superset of urdfdom's: joints anywhere, every parent and child element, both
//    readings of the entities), and a loop among them is an error; a tree has none.
inline constexpr int kMaxNesting = 32;

// One <joint> element: its name, where it starts, and its parent and child link values.
struct JointEdges {
  std::string name;
  std::size_t pos;
  std::vector<std::string> parents, children;  // raw attribute values
};

// One pass over the elements: every joint's edges, and the nesting depth checked.
inline std::vector<JointEdges> scanJoints(const std::string& file, const std::string& text) {
  std::vector<JointEdges> joints;
  std::vector<int> openJoint;  // per open element: the innermost open joint (-1: none)
  const std::size_t n = text.size();
  for (std::size_t i = text.find('<'); i != std::string::npos && i < n; i = text.find('<', i)) {
    auto skipPast = [&](std::size_t from, const char* end) {
      const std::size_t k = text.find(end, from);
      i = k == std::string::npos ? n : k + std::char_traits<char>::length(end);
    };
    if (text.compare(i, 4, "<!--") == 0) skipPast(i + 4, "-->");
    else if (text.compare(i, 9, "<![CDATA[") == 0) skipPast(i + 9, "]]>");
    else if (startsWithNoCase(text, i, "<?xml")) {
      i = skipXmlDeclaration(text, i);
      if (i == std::string::npos) break;
    } else if (text.compare(i, 2, "</") == 0) {
      if (!openJoint.empty()) openJoint.pop_back();
      skipPast(i + 2, ">");
    } else if (i + 1 >= n || !xmlNameStart(text[i + 1])) {
      skipPast(i + 1, ">");  // "<!DOCTYPE …>", "<?pi …>", "<" + anything else: to the first '>'
    } else {
      StartTag tag;
      if (!readStartTag(text, i, tag)) break;
      int joint = openJoint.empty() ? -1 : openJoint.back();
      if (tag.name == "joint") {
        joints.push_back({xmlDecoded(tag.nameAttr, true), i, {}, {}});
        joint = static_cast<int>(joints.size()) - 1;
      } else if (joint >= 0 && (tag.name == "parent" || tag.name == "child") && tag.hasLink) {
        auto& j = joints[static_cast<std::size_t>(joint)];
        (tag.name == "parent" ? j.parents : j.children).push_back(tag.linkAttr);
      }
      if (!tag.empty) {
        openJoint.push_back(joint);
        if (static_cast<int>(openJoint.size()) > kMaxNesting)
          throw UrdfError(file, enclosingElement(text, i),
                          "line " + std::to_string(lineOf(text, i)) + ": elements nested deeper than " +
                              std::to_string(kMaxNesting));
      }
      i = tag.end;
    }
  }
  return joints;
}

// A depth-first search over the links, parent → child, with the names read one way
// (`utf8`: how the entities decode); throws at the first joint that closes a loop.
inline void checkNoLoop(const std::string& file, const std::string& text, const std::vector<JointEdges>& joints,
                        bool utf8) {
  std::map<std::string, int> id;
  std::vector<std::string> names;
  struct Edge {
    int to;
    std::size_t joint;
  };
  std::vector<std::vector<Edge>> out;
  auto idOf = [&](const std::string& raw) {
    // urdfdom takes the value as a C string: a decoded NUL (&#0;) ends it.
    std::string name = xmlDecoded(raw, utf8);
    name.resize(std::min(name.size(), name.find('\0')));
    const auto [it, added] = id.emplace(name, static_cast<int>(out.size()));
    if (added) {
      out.emplace_back();
      names.push_back(name);
    }
    return it->second;
  };
  for (std::size_t j = 0; j < joints.size(); ++j)
    for (const std::string& p : joints[j].parents)
      for (const std::string& c : joints[j].children) {
        const int from = idOf(p);
        const int to = idOf(c);
        out[static_cast<std::size_t>(from)].push_back({to, j});
      }
  std::vector<int> state(out.size(), 0);  // 0 new, 1 on the path, 2 done
  for (std::size_t root = 0; root < out.size(); ++root) {
    if (state[root]) continue;
    std::vector<std::pair<int, std::size_t>> path{{static_cast<int>(root), 0}};  // link, next edge
    state[root] = 1;
    while (!path.empty()) {
      const int link = path.back().first;
      const auto& edges = out[static_cast<std::size_t>(link)];
      if (path.back().second == edges.size()) {
        state[static_cast<std::size_t>(link)] = 2;
        path.pop_back();
        continue;
      }
      const Edge e = edges[path.back().second++];
      if (state[static_cast<std::size_t>(e.to)] == 1) {
        const JointEdges& j = joints[e.joint];
        throw UrdfError(file, "joint [" + j.name + "]",
                        "line " + std::to_string(lineOf(text, j.pos)) + ": closes a kinematic loop: link [" +
                            names[static_cast<std::size_t>(e.to)] +
                            "] would be its own ancestor (a URDF is a tree from one root link)");
      }
      if (state[static_cast<std::size_t>(e.to)] == 0) {
        state[static_cast<std::size_t>(e.to)] = 1;
        path.emplace_back(e.to, 0);
      }
    }
  }
}

inline void checkStructure(const std::string& file, const std::string& text) {
  const std::vector<JointEdges> joints = scanJoints(file, text);
  for (const bool utf8 : {true, false}) checkNoLoop(file, text, joints, utf8);
}

// The element urdfdom's message names in brackets ("joint [x]", "Link [y]"), "" if none.
inline std::string elementNamedIn(const std::string& msg) {
  for (std::size_t p = 0; p < msg.size(); ++p)
    for (const char* kind : {"joint", "Joint", "link", "Link", "Inertial"}) {
      const std::size_t n = std::char_traits<char>::length(kind);
      if (msg.compare(p, n, kind) != 0) continue;
      const std::size_t open = msg.find('[', p + n);
      const std::size_t close = open == std::string::npos ? open : msg.find(']', open + 1);
      if (close == std::string::npos) return "";
      return std::string(kind) + " [" + msg.substr(open + 1, close - open - 1) + "]";
    }
  return "";
}

}  // namespace romrl::detail::urdf_internal
