// Files corridor reads and writes, handled so that no input can block, exhaust memory or make a
// command write outside the place it was given (issue 12, docs/cli.md "Files").
//
// Every reader of a user's file goes through read_regular_file: a FIFO, a device (/dev/zero), a
// socket or a directory is refused before anything is read (they may block forever or never
// end), and a file above the reader's size cap is refused unread. Every writer goes through
// write_file_atomically: the bytes go to a temporary file in the same folder, are flushed to
// disk and then renamed over the destination, so a full disk, `ulimit -f` or a kill leaves the
// previous file untouched (or no file) and never a truncated one. A symbolic link at the
// destination is refused rather than followed, and a destination that is one of the command's
// input files is refused. Names that come from inside files (a scenario's `name`) pass through
// safe_file_name before they become part of a path.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

#include "corridor/core/result.h"

namespace corridor {

// Reads the whole of the regular file `path`, refusing it unread when it is not a regular file
// (after following symbolic links) or when it holds more than `max_bytes`. `what` names the kind
// of file in messages ("a scenario", "a plan"). Errors: kIo when it cannot be opened or read
// (the message says why, from errno), kInvalidInput when it is not a regular file or too large.
// Opens with O_NONBLOCK so that a FIFO never blocks the open itself.
Result<std::string> read_regular_file(const std::string& path, std::size_t max_bytes,
                                      std::string_view what);

// The checks of read_regular_file without the read, for readers that hand the path to a library
// that streams it (libosmium, liboctomap): refuses what read_regular_file refuses (not a regular
// file, more than `max_bytes`), with the same messages and codes.
Status check_regular_file(const std::string& path, std::size_t max_bytes, std::string_view what);

struct AtomicWriteOptions {
  // Write through a symbolic link at the destination (replace the link's target). Off: a link
  // there is refused, so that a link planted at an output path cannot redirect the write.
  bool follow_symlinks = false;
};

// Writes `contents` to `path` atomically: a temporary file `.<name>.tmp-XXXXXX` in the same
// folder, fsync'ed, then renamed over `path` (permissions 0666 less the umask, like a plain
// create). On any failure the temporary file is removed and `path` is as it was. Errors (kIo)
// name the path and the reason.
Status write_file_atomically(const std::string& path, std::string_view contents,
                             const AtomicWriteOptions& options = {});

// Refuses (kInvalidInput) an output `output` that is the same file as one of `inputs` (same
// device and inode, or the same absolute path when the file does not exist yet), so that a
// command never overwrites what it reads: "plan.json: refusing to overwrite the input file
// plan.json (--output)". `flag` names the option in the message. Empty paths are ignored.
Status refuse_overwriting_inputs(const std::string& output,
                                 std::initializer_list<std::string_view> inputs,
                                 std::string_view flag);

// `name` as one safe path component: bytes outside [A-Za-z0-9._+-] (slashes, control
// characters, spaces, non-ASCII) become '_', a leading '.' becomes '_' (no "..", no hidden
// files), at most 100 bytes, and "unnamed" when empty. Deterministic, so the same scenario always
// gets the same file names. Names that differ only in replaced bytes map to the same component:
// callers that write one file per name must check for such collisions.
std::string safe_file_name(std::string_view name);

// "12.3 GiB": bytes for messages, in binary units.
std::string format_bytes(double bytes);

}  // namespace corridor
