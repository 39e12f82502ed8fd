// amesh-worker: runs one engine call (a job on standard input, as core/engines/worker_process.cpp
// writes it) and writes the reply to standard output. Started afresh for every call by the
// engines (never a fork of the caller), killed by the caller on cancel; a crash here is reported
// by the caller as the engine's failure.
#include <unistd.h>

#include "core/engines/worker_process.h"

int main() {
  amesh::engines::worker_main(0, 1);
  // No exit handlers and no leak report of the engines' libraries: the reply is all the caller
  // reads, and it has been written.
  ::_exit(0);
}
