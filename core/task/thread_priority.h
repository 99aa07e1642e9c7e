#pragma once
// Background work that leaves the interactive thread room. On this 2-core class of machine a
// training that keeps every core busy delays the GUI thread's turn by tens of milliseconds
// (measured: 51 heartbeat gaps over 30 ms in 57 Live strokes) although the GUI thread itself
// has little to do; background threads at a lower priority give way to it at once and still
// use every core when it is idle.

namespace tof {

/// Lowers the calling thread's scheduling priority (Linux: nice +10 for this thread only;
/// elsewhere nothing). It cannot be raised again without privileges: call it on threads that
/// only ever do background work.
void lowerThisThreadPriority();

/// From now on every TBB worker thread lowers its own priority when it first joins the
/// scheduler (threads that call into TBB themselves, such as the GUI thread, keep theirs).
/// Call once, at the start of an interactive program; later calls do nothing.
void runParallelWorkersInTheBackground();

}  // namespace tof
