// amesh-worker: runs engine calls for the process that started it (jobs on the channel that is its
// standard input, as core/engines/worker_process.cpp sends them; each reply back on it). Started
// by the engines (never a fork of the caller) and kept for further jobs while they succeed,
// killed by the caller on cancel; a crash here is reported by the caller as the engine's failure.
#include <unistd.h>

#include "core/engines/worker_process.h"

int main() {
  amesh::engines::worker_main(0);
  // No exit handlers and no leak report of the engines' libraries: the replies are all the caller
  // reads, and they have been written.
  ::_exit(0);
}
