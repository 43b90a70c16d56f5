"""Step the controller by hand and look inside one step: the scans per height, each PMF, L_a, L_r, eq. (5).

    python examples/02_step_and_inspect_pmfs.py

Every stage of a step is in its record (``StepRecord`` and its ``control``, a ``ControlRecord``): the page's
panels, the metrics and the tests all read the same record.
"""

import numpy as np

from playground import Simulator, load_scene

sim = Simulator(load_scene("paper_situation_c"))
# run until the arms' sensor first says the robot must turn (eq. 5), or at most 20 s
rec = sim.step()
while not rec.control.rotation_needed_h.any() and rec.t_s < 20 and not sim.done:
    rec = sim.step()

c = rec.control
print(f"t = {rec.t_s:.2f} s, pose x={rec.pose[0]:.2f} m y={rec.pose[1]:.2f} m yaw={np.degrees(rec.pose[2]):.1f} deg")
for scan, h, la, lr, turn in zip(rec.scans, c.heights_m, c.movable_width_h, c.robot_width_h, c.rotation_needed_h):
    print(
        f"  LRF at {h:.2f} m: {len(scan.ranges_m)} beams, nearest {scan.ranges_m.min():.2f} m; "
        f"L_a = {la:.2f} m, L_r = {lr:.2f} m, eq. (5) says turn: {bool(turn)}"
    )
deg = np.degrees(c.phi_rad)
k_out = int(np.argmin(np.abs(np.angle(np.exp(1j * (c.phi_rad - c.phi_out_rad))))))  # φ_out's grid direction
print(f"  travel: φ_out = {np.degrees(c.phi_out_rad):.0f} deg, tμ_mix there {c.mu_mix[k_out]:.2f}, v = {c.v:.2f} m/s")
print(f"  h(ψ) peaks at ψ_ori = {np.degrees(c.psi_ori_rad):.0f} deg, ω = {c.omega:.2f} rad/s")
# the per-height obstacle PMFs: how much of the circle of directions each height forbids
for h, row in zip(c.heights_m, c.mu_obstacle_h):
    print(
        f"  tμ_o at {h:.2f} m: {np.mean(row < 0.5):.0%} of directions below 0.5, "
        f"tμ_o(0 deg) = {row[np.argmin(np.abs(deg))]:.2f}"
    )
