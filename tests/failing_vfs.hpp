// An SQLite VFS for tests that makes the real store meet real write errors:
// SQLite's own "unix" VFS, whose writes and syncs of database and WAL files
// fail on demand (SQLITE_FULL with errno ENOSPC, as a full disk answers, or
// SQLITE_IOERR with EIO, as a failing device does). Installed as SQLite's
// default VFS, so that the store under test opens through it as it opens in
// production, with no option of its own; while nothing fails, every call
// goes straight to "unix".
#pragma once

#include <string>

namespace ftclab::testing {

enum class WriteFailure { none, disk_full, io_error };

// Registers the VFS as the default (once; later calls do nothing). Call it
// before the store under test is opened.
void install_failing_vfs();

// From now on, every write and sync of a database or WAL file fails so.
void fail_writes(WriteFailure failure);

// From now on, a write whose bytes contain `bytes` fails with SQLITE_FULL
// ("" : none): a store that refuses one document for good while it takes
// every other change.
void refuse_writes_containing(const std::string& bytes);

// Writes and syncs refused since the VFS was installed.
long long refused_writes();

}  // namespace ftclab::testing
