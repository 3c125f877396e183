#pragma once
// The example's control loop, shared by the host program and the Cortex-M firmware: a policy embedded as
// flash data (tdgr_policy.h, written by `tdgr-run embed`), verified in place, run from a static arena,
// closing the loop on a small stand-in plant (no simulator on a microcontroller). Every action is
// printed as its float bits, so the host's and the firmware's outputs can be compared byte for byte.

// Writes one line of text (no newline included); the platform decides where it goes.
using WriteLine = void (*)(const char* line);

// Runs `steps` control steps; returns 0 on success, non-zero (after a line saying why) on failure.
int run_policy_demo(WriteLine write, int steps);
