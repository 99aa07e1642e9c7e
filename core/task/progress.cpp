#include "core/task/progress.h"

#include "core/error/errors.h"

namespace tof {

void CancelToken::throwIfCancelled() const {
  if (isCancelled()) throw CancelledError();
}

}  // namespace tof
