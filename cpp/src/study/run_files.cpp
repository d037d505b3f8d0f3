#include "postcapture/study/run_files.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "postcapture/study/output_schema.hpp"

namespace postcapture {

namespace {

// The column names, then their units and the provenance as comment lines (which
// numpy's loadtxt and pandas' comment='#' skip).
void write_header(const RunResult& r, std::ostream& out) {
  const std::vector<std::string> cols = csv_columns(r), units = csv_units(r);
  for (size_t i = 0; i < cols.size(); ++i) out << (i ? "," : "") << cols[i];
  out << "\n# units: ";
  for (size_t i = 0; i < units.size(); ++i) out << (i ? "," : "") << units[i];
  out << "\n# " << r.provenance << "\n";
}

// Rows of csv_table from `first` on, each number the shortest text that reads
// back to the same double (std::to_chars: several times faster than a stream's
// formatting, which took a quarter of a run), written in blocks of rows.
void write_rows(const MatX& table, Eigen::Index first, std::ostream& out) {
  constexpr size_t kNumber = 24, kBlock = 1 << 16;  // 24: "-2.2250738585072014e-308", the longest
  std::string text;
  text.reserve(kBlock + static_cast<size_t>(table.cols()) * (kNumber + 1));
  auto flush = [&] {
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    text.clear();
  };
  for (Eigen::Index k = first; k < table.rows(); ++k) {
    for (Eigen::Index j = 0; j < table.cols(); ++j) {
      char number[kNumber + 1];
      char* end = std::to_chars(number, number + kNumber, table(k, j)).ptr;
      *end = j + 1 < table.cols() ? ',' : '\n';
      text.append(number, end + 1);
    }
    if (text.size() >= kBlock) flush();
  }
  flush();
}

// A comment line (numpy's loadtxt and pandas' comment='#' skip it).
void write_end(const RunResult& r, std::ostream& out) {
  if (!r.complete) out << "# incomplete: interrupted; the rows end at the last output reached\n";
}

// Writes a file under a temporary name and renames it when complete, so that a
// file of this name is never half-written (a killed or failed write leaves only
// the temporary, which is removed on failure). A device or a pipe (/dev/null)
// is written in place: a rename would replace it with a regular file.
template <class Write>
auto write_file_atomically(const std::string& path, Write&& write) {
  namespace fs = std::filesystem;
  if (fs::exists(path) && !fs::is_regular_file(path) && !fs::is_directory(path)) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::invalid_argument("cannot write file '" + path + "'");
    return write(out);
  }
  const std::string partial = path + ".partial";
  std::ofstream out(partial, std::ios::binary);
  if (!out) throw std::invalid_argument("cannot write file '" + path + "'");
  auto result = [&] {
    try {
      return write(out);
    } catch (...) {  // e.g. the run failed: no temporary is left behind
      out.close();
      std::remove(partial.c_str());
      throw;
    }
  }();
  out.close();
  if (!out) {
    std::remove(partial.c_str());
    throw std::runtime_error("writing file '" + path + "' failed");
  }
  if (std::rename(partial.c_str(), path.c_str()) != 0) {
    std::remove(partial.c_str());
    throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
  }
  return result;
}

}  // namespace

void write_csv(const RunResult& r, std::ostream& out) {
  write_header(r, out);
  write_rows(csv_table(r), 0, out);
  write_end(r, out);
}

void write_csv(const RunResult& r, const std::string& path) {
  write_file_atomically(path, [&](std::ostream& out) {
    write_csv(r, out);
    return 0;
  });
}

namespace {

// A run streamed chunk by chunk into `rows(chunk, table, from, first)`: the CSV
// table of each chunk, written from row `from` (a later chunk's first row is the
// previous one's last). With keep_every > 0, every keep_every-th row (and the
// last) is also kept in *kept.
template <class Rows>
RunResult stream_table(const Scenario& s, const RunOptions& o, Rows&& rows, long keep_every, MatX* kept) {
  std::vector<VecX> held;
  VecX last;
  long row = 0;  // index of the next row written
  RunResult r = run_scenario(s, o, [&](const RunResult& chunk, bool first) {
    const Eigen::Index from = first ? 0 : 1;
    const MatX table = csv_table(chunk);
    rows(chunk, table, from, first);
    if (!kept || keep_every <= 0) return;
    for (Eigen::Index k = from; k < table.rows(); ++k, ++row) {
      last = table.row(k).transpose();
      if (row % keep_every == 0) held.push_back(last);
    }
  });
  if (kept && keep_every > 0) {
    if ((row - 1) % keep_every != 0 && last.size()) held.push_back(last);
    kept->resize(static_cast<Eigen::Index>(held.size()), last.size());
    for (size_t k = 0; k < held.size(); ++k) kept->row(static_cast<Eigen::Index>(k)) = held[k].transpose();
  }
  return r;
}

// A Python string literal of a column name (the .npy header is a Python dict).
std::string python_literal(const std::string& name) {
  std::string out = "'";
  for (const char c : name) {
    if (c == '\\' || c == '\'') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out += c;
    }
  }
  return out + "'";
}

// The header of a .npy file of `rows` records of float64 fields named `columns`,
// padded to `size` bytes (0: the smallest multiple of 64 with room for any row
// count, so that the header can be rewritten in place once the rows are known).
// Format 1.0; 2.0 if the header outgrows its 16-bit length; 3.0 (UTF-8) for
// names that are not ASCII.
std::string npy_header(const std::vector<std::string>& columns, long rows, size_t size) {
  const uint16_t probe = 1;
  const bool little = *reinterpret_cast<const unsigned char*>(&probe) == 1;
  std::string dict = "{'descr': [";
  bool ascii = true;
  for (const std::string& c : columns) {
    for (const char ch : c) ascii = ascii && static_cast<unsigned char>(ch) < 0x80;
    dict += "(" + python_literal(c) + (little ? ", '<f8'), " : ", '>f8'), ");
  }
  dict += "], 'fortran_order': False, 'shape': (" + std::to_string(rows) + ",), }";
  constexpr size_t kRoom = 20;  // digits of any row count
  const bool wide = !ascii || 10 + dict.size() + kRoom + 64 > 0xffff;
  const size_t prefix = wide ? 12 : 10;
  if (size == 0) size = (prefix + dict.size() + kRoom + 1 + 63) / 64 * 64;
  std::string h = "\x93NUMPY";
  h += static_cast<char>(!ascii ? 3 : wide ? 2 : 1);
  h += '\0';
  const size_t length = size - prefix;
  for (size_t byte = 0; byte < prefix - 8; ++byte) h += static_cast<char>((length >> (8 * byte)) & 0xff);
  h += dict;
  h.append(size - h.size() - 1, ' ');
  return h + '\n';
}

}  // namespace

RunResult run_scenario_to_csv(const Scenario& s, const RunOptions& o, std::ostream& out, long keep_every,
                              MatX* kept) {
  auto rows = [&](const RunResult& chunk, const MatX& table, Eigen::Index from, bool first) {
    if (first) write_header(chunk, out);
    write_rows(table, from, out);
  };
  RunResult r = stream_table(s, o, rows, keep_every, kept);
  write_end(r, out);
  return r;
}

RunResult run_scenario_to_csv(const Scenario& s, const RunOptions& o, const std::string& path, long keep_every,
                              MatX* kept) {
  return write_file_atomically(path, [&](std::ostream& out) { return run_scenario_to_csv(s, o, out, keep_every, kept); });
}

std::string run_stem(const Scenario& scenario, const RunOptions& options) {
  const bool control = options.control.value_or(scenario.control.enabled);
  bool linear = false;
  if (options.geometric_stiffening) {
    linear = !*options.geometric_stiffening;
  } else {
    int beams = 0, stiffened = 0;
    for (const Model* m : {&scenario.chaser, &scenario.payload})
      for (const Body& b : m->bodies)
        if (b.flexible) ++beams, stiffened += b.beam.geometric_stiffening;
    linear = beams > 0 && stiffened == 0;
  }
  std::string stem = scenario.name + "_" + options.impact.value_or(scenario.impact) + "_" +
                     options.impact_model.value_or(scenario.impact_model) + "_" +
                     (control ? "controlled" : "uncontrolled") + (linear ? "_linear" : "");
  if (scenario.overrides.empty()) return stem;
  // Studies of one scenario with different overrides keep their own files in one
  // folder: 32 bits of the overrides' FNV-1a hash (each output's provenance lists them).
  std::uint64_t hash = 14695981039346656037ull;
  for (const Override& v : scenario.overrides)
    for (const char c : v.key + "=" + v.value + "\n") hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(hash >> 32));
  return stem + "_set-" + hex;
}

RunResult run_scenario_to_npy(const Scenario& s, const RunOptions& o, const std::string& path) {
  return write_file_atomically(path, [&](std::ostream& out) {
    std::vector<std::string> columns;
    size_t header = 0;
    long count = 0;
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    auto rows = [&](const RunResult& chunk, const MatX& table, Eigen::Index from, bool first) {
      if (first) {
        columns = csv_columns(chunk);
        for (size_t i = 0; i < columns.size(); ++i)
          for (size_t j = 0; j < i; ++j)
            if (columns[i] == columns[j])
              throw std::invalid_argument("column '" + columns[i] + "' appears twice (a body's name makes another's column): a .npy file needs distinct names");
        const std::string h = npy_header(columns, 0, 0);
        header = h.size();
        out.write(h.data(), static_cast<std::streamsize>(h.size()));
      }
      const RowMajor part = table.bottomRows(table.rows() - from);
      out.write(reinterpret_cast<const char*>(part.data()), static_cast<std::streamsize>(part.size() * sizeof(double)));
      count += part.rows();
    };
    RunResult r = stream_table(s, o, rows, 0, nullptr);
    const std::string h = npy_header(columns, count, header);  // the row count, now known
    out.seekp(0);
    out.write(h.data(), static_cast<std::streamsize>(h.size()));
    return r;
  });
}

}  // namespace postcapture
