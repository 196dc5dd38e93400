#include "failing_vfs.hpp"

#include <sqlite3.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string_view>

namespace ftclab::testing {
namespace {

std::atomic<WriteFailure> g_failure{WriteFailure::none};
std::mutex g_needle_mutex;
std::string g_needle;
std::atomic<long long> g_refused{0};

sqlite3_vfs* g_unix = nullptr;  // the VFS wrapped
sqlite3_vfs g_vfs;

// A file of the wrapping VFS: our header, then the real file's bytes.
struct File {
  sqlite3_file base;
  bool failable;  // a database or WAL file (not a temporary one)
  sqlite3_file* real() { return reinterpret_cast<sqlite3_file*>(this + 1); }
};

File* as_file(sqlite3_file* f) { return reinterpret_cast<File*>(f); }
sqlite3_file* real(sqlite3_file* f) { return as_file(f)->real(); }

// SQLITE_OK, or the error this write must fail with.
int refusal(File* f, const void* data, int bytes) {
  if (!f->failable) return SQLITE_OK;
  switch (g_failure.load()) {
    case WriteFailure::disk_full:
      ++g_refused;
      errno = ENOSPC;
      return SQLITE_FULL;
    case WriteFailure::io_error:
      ++g_refused;
      errno = EIO;
      return SQLITE_IOERR_WRITE;
    case WriteFailure::none: break;
  }
  if (!data) return SQLITE_OK;
  const std::lock_guard<std::mutex> lock(g_needle_mutex);
  if (g_needle.empty()) return SQLITE_OK;
  const std::string_view written(static_cast<const char*>(data), static_cast<std::size_t>(bytes));
  if (written.find(g_needle) == std::string_view::npos) return SQLITE_OK;
  ++g_refused;
  errno = ENOSPC;
  return SQLITE_FULL;
}

int x_close(sqlite3_file* f) {
  sqlite3_file* r = real(f);
  return r->pMethods ? r->pMethods->xClose(r) : SQLITE_OK;
}
int x_read(sqlite3_file* f, void* p, int n, sqlite3_int64 o) { return real(f)->pMethods->xRead(real(f), p, n, o); }
int x_write(sqlite3_file* f, const void* p, int n, sqlite3_int64 o) {
  if (const int rc = refusal(as_file(f), p, n)) return rc;
  return real(f)->pMethods->xWrite(real(f), p, n, o);
}
int x_truncate(sqlite3_file* f, sqlite3_int64 size) { return real(f)->pMethods->xTruncate(real(f), size); }
int x_sync(sqlite3_file* f, int flags) {
  if (as_file(f)->failable && g_failure.load() != WriteFailure::none) {
    ++g_refused;
    errno = g_failure.load() == WriteFailure::disk_full ? ENOSPC : EIO;
    return g_failure.load() == WriteFailure::disk_full ? SQLITE_FULL : SQLITE_IOERR_FSYNC;
  }
  return real(f)->pMethods->xSync(real(f), flags);
}
int x_file_size(sqlite3_file* f, sqlite3_int64* size) { return real(f)->pMethods->xFileSize(real(f), size); }
int x_lock(sqlite3_file* f, int l) { return real(f)->pMethods->xLock(real(f), l); }
int x_unlock(sqlite3_file* f, int l) { return real(f)->pMethods->xUnlock(real(f), l); }
int x_check_reserved(sqlite3_file* f, int* out) { return real(f)->pMethods->xCheckReservedLock(real(f), out); }
int x_file_control(sqlite3_file* f, int op, void* arg) { return real(f)->pMethods->xFileControl(real(f), op, arg); }
int x_sector_size(sqlite3_file* f) { return real(f)->pMethods->xSectorSize(real(f)); }
int x_device_characteristics(sqlite3_file* f) { return real(f)->pMethods->xDeviceCharacteristics(real(f)); }
int x_shm_map(sqlite3_file* f, int page, int size, int extend, void volatile** p) {
  return real(f)->pMethods->xShmMap(real(f), page, size, extend, p);
}
int x_shm_lock(sqlite3_file* f, int offset, int n, int flags) { return real(f)->pMethods->xShmLock(real(f), offset, n, flags); }
void x_shm_barrier(sqlite3_file* f) { real(f)->pMethods->xShmBarrier(real(f)); }
int x_shm_unmap(sqlite3_file* f, int del) { return real(f)->pMethods->xShmUnmap(real(f), del); }
int x_fetch(sqlite3_file* f, sqlite3_int64 o, int n, void** p) { return real(f)->pMethods->xFetch(real(f), o, n, p); }
int x_unfetch(sqlite3_file* f, sqlite3_int64 o, void* p) { return real(f)->pMethods->xUnfetch(real(f), o, p); }

const sqlite3_io_methods kMethods = {3,          x_close,     x_read,           x_write,
                                     x_truncate, x_sync,      x_file_size,      x_lock,
                                     x_unlock,   x_check_reserved, x_file_control, x_sector_size,
                                     x_device_characteristics, x_shm_map, x_shm_lock, x_shm_barrier,
                                     x_shm_unmap, x_fetch, x_unfetch};

int x_open(sqlite3_vfs*, sqlite3_filename name, sqlite3_file* f, int flags, int* out_flags) {
  File* file = as_file(f);
  file->base.pMethods = nullptr;
  file->failable = (flags & (SQLITE_OPEN_MAIN_DB | SQLITE_OPEN_WAL | SQLITE_OPEN_MAIN_JOURNAL)) != 0;
  sqlite3_file* r = file->real();
  r->pMethods = nullptr;
  const int rc = g_unix->xOpen(g_unix, name, r, flags, out_flags);
  // Set even when the open failed but left methods: SQLite then closes it through us.
  if (r->pMethods) file->base.pMethods = &kMethods;
  return rc;
}

}  // namespace

void install_failing_vfs() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_unix = sqlite3_vfs_find("unix");
    if (!g_unix) throw std::runtime_error("no unix VFS");
    g_vfs = *g_unix;
    g_vfs.zName = "ftclab-failing";
    g_vfs.szOsFile = static_cast<int>(sizeof(File)) + g_unix->szOsFile;
    g_vfs.xOpen = x_open;
    g_vfs.pNext = nullptr;
    if (sqlite3_vfs_register(&g_vfs, 1) != SQLITE_OK) throw std::runtime_error("cannot register the failing VFS");
  });
}

void fail_writes(WriteFailure failure) { g_failure.store(failure); }

void refuse_writes_containing(const std::string& bytes) {
  const std::lock_guard<std::mutex> lock(g_needle_mutex);
  g_needle = bytes;
}

long long refused_writes() { return g_refused.load(); }

}  // namespace ftclab::testing
