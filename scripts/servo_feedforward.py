"""Servo playback of the regular walk (gaitbot, default generator) in MuJoCo with the joint
feed-forward from the pattern (``after``: ``pattern.tau``) or computed by ``gait.sim`` from the
arrays alone (``before``: MuJoCo's inverse dynamics in contact). Prints one JSON line: CoP
errors against the reference ZMP and base / sole errors at the end (m). See docs/sim.md.

    python3 scripts/servo_feedforward.py before|after
"""
import json
import sys
import time
from types import SimpleNamespace
import gait
from gait import sim

robot = gait.Robot.load("gaitbot")
p = gait.Generator(robot).generate(
    gait.WalkCommand.uniform(steps=14, step_length=0.15, step_width=0.19, apex_velocity=0.082)
)
which = sys.argv[1]
if which == "before":
    # The pattern's arrays without tau: the sim computes its own feed-forward (MuJoCo inverse dynamics).
    obj = SimpleNamespace(dt=p.dt, t=p.t, q=p.q, v=p.v, a=p.a, zmp_reference=p.zmp_reference,
                          zmp_multibody=p.zmp_multibody, phase=p.phase, joint_names=p.joint_names,
                          robot_name=p.robot_name, robot=p.robot)
else:
    obj = p
t0 = time.time()
res = sim.simulate(obj, mode="servo")
e = res.errors
out = dict(which=which, fell=res.fell, rms=e["reference"]["all"]["rms"], max=e["reference"]["all"]["max"],
           away_rms=e["reference"]["away"]["rms"], mb_rms=e["multibody"]["all"]["rms"],
           base=res.final_base_position_error, soles=res.final_sole_position_error,
           slip=res.foot_slip, torque_ratio=res.max_torque_ratio, seconds=time.time() - t0)
print(json.dumps(out))
