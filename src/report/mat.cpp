#include "mat.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <system_error>

#include "output_dir.hpp"
#include "writers.hpp"

#if defined(ADRCSM_WITH_MATLAB)
#include <matio.h>
#endif

namespace adrcsm::report {
namespace {

// The MATLAB variable name for a column name (see write_table_mat), before mat_names makes
// it unique.
std::string mat_name(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
      c = '_';
  if (out.empty() || !((out[0] >= 'a' && out[0] <= 'z') || (out[0] >= 'A' && out[0] <= 'Z')))
    out = "x" + out;
  return out.substr(0, 63);  // namelengthmax
}

}  // namespace

std::vector<std::string> mat_names(const std::vector<std::string>& names,
                                   const std::vector<std::string>& taken) {
  std::set<std::string> used(taken.begin(), taken.end());
  std::vector<std::string> out;
  for (const auto& n : names) {
    const std::string base = mat_name(n);
    std::string name = base;
    for (int k = 2; used.count(name); ++k) {
      std::string suffix(1, '_');
      suffix += std::to_string(k);
      name = base.substr(0, 63 - suffix.size()) + suffix;
    }
    used.insert(name);
    out.push_back(name);
  }
  return out;
}

#if defined(ADRCSM_WITH_MATLAB)

bool mat_available() { return true; }

namespace {

/// An open .mat file at a temporary name, renamed onto its path by commit().
class MatFile {
 public:
  explicit MatFile(const std::filesystem::path& path)
      : path_(path),
        temp_(path.parent_path() /
              ("." + path.filename().string() + ".tmp-" + std::to_string(::getpid()))) {
    mat_ = Mat_CreateVer(temp_.c_str(), nullptr, MAT_FT_MAT5);
    if (!mat_)
      throw std::runtime_error(user_path(path_).string() + ": cannot create the .mat file");
  }
  ~MatFile() {
    if (mat_) Mat_Close(mat_);
    if (!committed_) {
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    }
  }
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;

  /// Writes var and frees it.
  void write(matvar_t* var) {
    if (!var) throw std::runtime_error(user_path(path_).string() + ": cannot make a .mat variable");
    const int rc = Mat_VarWrite(mat_, var, MAT_COMPRESSION_NONE);
    Mat_VarFree(var);
    if (rc != 0)
      throw std::runtime_error(user_path(path_).string() + ": cannot write a .mat variable");
  }
  void column(const std::string& name, const std::vector<double>& v) {
    std::size_t dims[2] = {v.size(), 1};
    // matio copies nothing with MAT_F_DONT_COPY_DATA and frees nothing it did not allocate.
    write(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                        const_cast<double*>(v.data()), MAT_F_DONT_COPY_DATA));
  }
  void text(const std::string& name, const std::string& value) {
    std::size_t dims[2] = {1, value.size()};
    write(Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UTF8, 2, dims,
                        const_cast<char*>(value.data()), MAT_F_DONT_COPY_DATA));
  }
  void commit() {
    const int rc = Mat_Close(mat_);
    mat_ = nullptr;
    if (rc != 0)
      throw std::runtime_error(user_path(path_).string() + ": cannot close the .mat file");
    std::error_code ec;
    std::filesystem::rename(temp_, path_, ec);
    if (ec) throw std::runtime_error(user_path(path_).string() + ": " + ec.message());
    committed_ = true;
  }
  mat_t* get() { return mat_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_, temp_;
  mat_t* mat_ = nullptr;
  bool committed_ = false;
};

matvar_t* scalar(double v) {
  std::size_t dims[2] = {1, 1};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &v, 0);  // copied
}

}  // namespace

void write_trace_mat(const std::filesystem::path& path, const TraceColumns& trace,
                     const sim::Metrics& metrics, const std::string& scenario,
                     const std::string& controller) {
  MatFile f(path);
  for (std::size_t i = 0; i < std::size(sim::kTraceColumns); ++i)
    f.column(sim::kTraceColumns[i].name, trace.column[i]);
  std::vector<std::string> names = metric_names();
  names.push_back("samples");
  std::vector<const char*> fields;
  for (const auto& n : names) fields.push_back(n.c_str());
  fields.push_back(nullptr);  // the list's end
  std::size_t dims[2] = {1, 1};
  matvar_t* st = Mat_VarCreateStruct2("metrics", 2, dims, fields.data());
  if (!st) throw std::runtime_error(user_path(path).string() + ": cannot make the metrics struct");
  for (std::size_t i = 0; i + 1 < names.size(); ++i) {
    const double v = metric_value(metrics, names[i]);
    Mat_VarSetStructFieldByName(st, fields[i], 0, scalar(std::isfinite(v) ? v : std::nan("")));
  }
  Mat_VarSetStructFieldByName(st, "samples", 0, scalar(static_cast<double>(metrics.samples)));
  f.write(st);
  f.text("scenario", scenario);
  f.text("controller", controller);
  f.commit();
}

void write_table_mat(const std::filesystem::path& path, const MatTable& table,
                     const std::string& scenario) {
  MatFile f(path);
  std::vector<std::string> column_names;
  for (const auto& c : table.columns) column_names.push_back(c.name);
  const std::vector<std::string> names = mat_names(column_names, {"scenario"});
  for (std::size_t k = 0; k < table.columns.size(); ++k) {
    const auto& c = table.columns[k];
    const std::string& name = names[k];
    if (!c.is_text) {
      f.column(name, c.numbers);
      continue;
    }
    std::size_t dims[2] = {c.texts.size(), 1};
    matvar_t* cell = Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0);
    if (!cell)
      throw std::runtime_error(user_path(path).string() + ": cannot make the cell " + name);
    for (std::size_t i = 0; i < c.texts.size(); ++i) {
      std::size_t d[2] = {1, c.texts[i].size()};
      // Copied (flag 0), so that Mat_VarFree of the cell frees what it owns.
      Mat_VarSetCell(cell, static_cast<int>(i),
                     Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UTF8, 2, d,
                                   const_cast<char*>(c.texts[i].data()), 0));
    }
    f.write(cell);
  }
  f.text("scenario", scenario);
  f.commit();
}

#else

bool mat_available() { return false; }

void write_trace_mat(const std::filesystem::path& path, const TraceColumns&, const sim::Metrics&,
                     const std::string&, const std::string&) {
  throw std::runtime_error(user_path(path).string() +
                           ": this adrcsm was built without .mat output (ADRCSM_WITH_MATLAB=OFF)");
}

void write_table_mat(const std::filesystem::path& path, const MatTable&, const std::string&) {
  throw std::runtime_error(user_path(path).string() +
                           ": this adrcsm was built without .mat output (ADRCSM_WITH_MATLAB=OFF)");
}

#endif

}  // namespace adrcsm::report
