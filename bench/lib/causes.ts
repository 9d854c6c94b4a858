/**
 * Why a goal is missed, as found by investigating (CPU and heap profiles with bench/profile.ts,
 * probes with bench/probes.ts, runs with other options); printed beside a missed goal. Keys are goal
 * ids or their prefix before "/" (see ./summary.ts); the first key that matches wins. The long form,
 * with the numbers and how to reproduce them, is in bench/NOTES.md. A cause is printed only when the
 * goal is missed in the run at hand; it was found on the code of src/core 5c83c41b33de and c45bec10a106
 * (the runs of 2026-12-24): re-check it when the solvers change.
 */
export const KNOWN_CAUSES: Record<string, string> = {
  'ccd-vs-three/spatial7':
    'spatial7 takes a median 3 look-ahead sweeps (≈ 3 µs each in the run of 2026-12-24) against three.js\'s 6 sweeps of ≈ 2.7 µs, so 1/3 of three.js\'s ≈ 17 µs a solve (≈ 5.6 µs) is out of reach of 3 sweeps; plain CCD needed about as many sweeps as three.js and succeeded less often when last measured (95.6 %). NOTES.md § CCD.',
  'fabrik-vs-fik':
    'our FABRIK keeps a real joint configuration (3×4 rigid transforms, joint angles in every pass); the CPU profile is flat (forward pass, sums, backward pass, one recomputation of the frames), no single hot spot. FIK moves bare points and never computes joint angles, and on spatial7 and the snakes solves with ball joints (an easier problem). Catching up would need moving bare points and computing the joint angles once (not tried). NOTES.md § FABRIK.',
  'dls-stretch':
    'beyond the reach bound the Jacobian methods take shifted Newton steps within a trust region (newtonStretch.ts); on snake1000 7 of 100 unreachable targets are still sliding along a shallow valley at iteration 100 (excess 2e-3 to 1.1e-2 m in the run of 2026-12-24 03:49); with 200 iterations all 100 end stretched. NOTES.md § Stretching.',
  'snake1000-frame/fabrik':
    'FABRIK: ≈ 0.45 ms a pass on snake1000, spread evenly over the forward pass, the sums, the backward pass and one recomputation of the frames (flat profile, no function above ≈ 12 % of the samples). NOTES.md § Frame budget.',
};
