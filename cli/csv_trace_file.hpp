// A trace streamed to a CSV file as the run makes it (trace_to_csv's bytes),
// published atomically by commit(); without commit() nothing is written.
#pragma once

#include <string>

#include "core/sim/trace.hpp"
#include "core/util/atomic_file.hpp"

namespace ftclab::cli {

class CsvTraceFile final : public TraceSink {
 public:
  explicit CsvTraceFile(const std::string& path) : file_(path) {}
  void begin(const std::vector<std::string>& columns) override {
    buffer_.clear();
    append_csv_header(buffer_, columns);
  }
  void row(const double* values, std::size_t count) override {
    append_csv_row(buffer_, values, count);
    if (buffer_.size() >= kFlushBytes) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  static constexpr std::size_t kFlushBytes = 1 << 20;
  void flush() {
    file_.write(buffer_);
    buffer_.clear();
  }
  AtomicFile file_;
  std::string buffer_;
};

}  // namespace ftclab::cli
