#include "sim/io/output_error.hpp"

#include <cerrno>

#include <gtest/gtest.h>

#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

// The machine's failures end the run with status 1 (OutputError); a path
// that does not exist is the user's to fix (InputError, status 2).
TEST(OutputErrorTest, TheMachinesFailuresAreNotBadInput) {
  for (int err : {ENOSPC, EIO, EROFS, EACCES, EDQUOT, EFBIG}) {
    try {
      ThrowCannotWrite("out/compare.csv", "write", err);
      FAIL() << "no throw for errno " << err;
    } catch (const InputError& e) {
      FAIL() << "errno " << err << " reported as bad input: " << e.what();
    } catch (const OutputError& e) {
      EXPECT_FALSE(IsPathMistake(err));
    }
  }
  try {
    ThrowCannotWrite("out/mc.ckpt", "write", ENOSPC, "checkpoint ");
  } catch (const OutputError& e) {
    EXPECT_STREQ(e.what(), "cannot write checkpoint 'out/mc.ckpt': write: No space left on device");
  }
}

TEST(OutputErrorTest, APathThatDoesNotExistIsBadInput) {
  for (int err : {ENOENT, ENOTDIR, EISDIR, ENAMETOOLONG, ELOOP}) {
    EXPECT_TRUE(IsPathMistake(err));
    EXPECT_THROW(ThrowCannotWrite("/nonexistent/x.json", "open", err), InputError) << err;
  }
  try {
    ThrowCannotWrite("/nonexistent/x.json", "open", ENOENT);
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "cannot write '/nonexistent/x.json': open: No such file or directory");
  }
}

}  // namespace
}  // namespace uavsec
