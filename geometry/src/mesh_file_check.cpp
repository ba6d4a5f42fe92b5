// check_declared_sizes: header counts against the file's size. The smallest possible encoding
// of an element bounds its bytes from below (an ASCII OFF vertex "0 0 0\n" is 6 bytes, a face
// at least 2; a PLY element at least 1 byte per property, ASCII or binary; a binary STL
// triangle exactly 50), so a header that promises more than the file can hold is refused
// before anything is allocated.
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "internal/mesh_file_check.hpp"
#include "strata/geometry/error.hpp"

namespace strata::detail {
namespace {

constexpr std::size_t kHeaderBytes = 1 << 16;  // headers are short; counts come in the first lines

std::string head_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string s(kHeaderBytes, '\0');
  in.read(s.data(), static_cast<std::streamsize>(s.size()));
  s.resize(static_cast<std::size_t>(in.gcount()));
  return s;
}

bool to_count(const std::string& token, unsigned long long& out) {
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), out);
  return ec == std::errc() && ptr == token.data() + token.size();
}

[[noreturn]] void too_big(const std::string& path, const std::string& what, unsigned long long need,
                          std::uintmax_t size) {
  throw Error("mesh file '" + path + "': the header declares " + what + ", which needs at least " +
              std::to_string(need) + " bytes, but the file has " + std::to_string(size) +
              " (truncated file or wrong header)");
}

// Saturating a * b + c, so that absurd counts cannot wrap around to small numbers.
unsigned long long mul_add(unsigned long long a, unsigned long long b, unsigned long long c) {
  if (b != 0 && a > (~0ULL - c) / b) return ~0ULL;
  return a * b + c;
}

void check_off(const std::string& path, const std::string& head, std::uintmax_t size) {
  // Tokens of the header, comments (# to end of line) removed.
  std::istringstream in(head);
  std::vector<std::string> tokens;
  std::string line;
  while (tokens.size() < 8 && std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream words(line);
    std::string w;
    while (tokens.size() < 8 && words >> w) tokens.push_back(w);
  }
  std::size_t i = 0;
  if (i < tokens.size() && tokens[i].size() >= 3 && tokens[i].compare(tokens[i].size() - 3, 3, "OFF") == 0) {
    const bool dimension = tokens[i].find('n') != std::string::npos;  // nOFF: a dimension follows
    ++i;
    if (i < tokens.size() && tokens[i] == "BINARY") return;  // binary counts: CGAL reads them; not checked here
    if (dimension) ++i;
  }
  unsigned long long nv = 0, nf = 0;
  if (i + 1 >= tokens.size() || !to_count(tokens[i], nv) || !to_count(tokens[i + 1], nf)) return;  // CGAL reports it
  const unsigned long long need = mul_add(nv, 6, mul_add(nf, 2, 0));
  if (need > size + 8)
    too_big(path, std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces", need, size);
}

void check_ply(const std::string& path, const std::string& head, std::uintmax_t size) {
  std::istringstream in(head);
  std::string line;
  unsigned long long need = 0, count = 0;
  std::string name, declared;
  auto close_element = [&](unsigned long long properties) { need = mul_add(count, properties, need); };
  unsigned long long properties = 0;
  bool in_element = false;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "element") {
      if (in_element) close_element(properties);
      std::string n;
      words >> name >> n;
      if (!to_count(n, count)) return;  // CGAL reports it
      declared += (declared.empty() ? "" : ", ") + n + " '" + name + "' elements";
      properties = 0;
      in_element = true;
    } else if (key == "property" && in_element) {
      ++properties;
    } else if (key == "end_header" || key == "end_header\r") {
      break;
    }
  }
  if (in_element) close_element(properties);
  if (need > size) too_big(path, declared, need, size);
}

void check_stl(const std::string& path, const std::string& head, std::uintmax_t size) {
  // CGAL reads a file as binary STL unless it starts with the word "solid".
  const bool ascii = head.size() >= 6 && head.compare(0, 5, "solid") == 0 &&
                     std::strchr(" \r\n\t", head[5]) != nullptr;
  if (ascii || head.size() < 84) return;
  std::uint32_t n = 0;
  std::memcpy(&n, head.data() + 80, 4);  // little-endian on every platform strata builds on
  const unsigned long long need = mul_add(n, 50, 84);
  if (need > size) too_big(path, std::to_string(n) + " triangles (binary STL)", need, size);
}

}  // namespace

void check_declared_sizes(const std::string& path, const std::string& ext) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw Error("mesh file '" + path + "': cannot read its size: " + ec.message());
  if (size == 0) throw Error("mesh file '" + path + "' is empty");
  const std::string head = head_of(path);
  if (ext == ".off") check_off(path, head, size);
  else if (ext == ".ply") check_ply(path, head, size);
  else if (ext == ".stl") check_stl(path, head, size);
}

}  // namespace strata::detail
