#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

namespace adaptsph {

StateWriter::~StateWriter() = default;
StateReader::~StateReader() = default;

// Strings are kept as one text, each ended by a newline (names hold none).
void StateWriter::write(const std::string& name, const std::vector<std::string>& texts) {
  std::string joined;
  for (const auto& t : texts) joined += t + '\n';
  write(name, joined);
}

double StateReader::real(const std::string& name) const {
  auto v = reals(name);
  if (v.size() != 1) throw RunError("checkpoint: '" + name + "' holds " + std::to_string(v.size()) + " values, not one");
  return v[0];
}

std::int64_t StateReader::integer(const std::string& name) const {
  auto v = integers(name);
  if (v.size() != 1) throw RunError("checkpoint: '" + name + "' holds " + std::to_string(v.size()) + " values, not one");
  return v[0];
}

std::vector<std::string> StateReader::texts(const std::string& name) const {
  std::vector<std::string> out;
  const std::string all = text(name);
  for (std::size_t start = 0; start < all.size();) {
    const std::size_t end = all.find('\n', start);
    out.push_back(all.substr(start, end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

}  // namespace adaptsph
