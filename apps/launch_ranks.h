// `dppo train --nproc N`: N local ranks of one run, started like torchrun starts them.
#pragma once

namespace dppo::cli {

// Starts this program's command line again (without --nproc) as ranks 0..nproc-1 with RANK,
// WORLD_SIZE, LOCAL_RANK, MASTER_ADDR (127.0.0.1 unless set) and MASTER_PORT (a free one unless
// set) in their environment, and waits for them all. Returns 0 if every rank succeeded, 130 if
// the run was interrupted, else the first failing rank's exit code.
int launch_local_ranks(int nproc);

}  // namespace dppo::cli
