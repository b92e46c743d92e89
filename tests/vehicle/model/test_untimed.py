"""MuJoCo's profiler is off while the car steps and back as it was afterwards, nested or not."""

import mujoco
import numpy as np

from vehicle.model.untimed import untimed


def _model():
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body></worldbody></mujoco>")
    return model, mujoco.MjData(model)


def test_steps_inside_are_untimed_and_the_same_and_the_clock_comes_back():
    model, data = _model()
    before = mujoco.get_mjcb_time()
    with untimed():
        with untimed():
            for _ in range(10):
                mujoco.mj_step(model, data)
        assert mujoco.get_mjcb_time() is not before  # the outer block still holds it
        mujoco.mj_step(model, data)
    untimed_state = data.qpos.copy()
    assert all(data.timer[i].duration == 0.0 for i in range(len(data.timer)))
    assert mujoco.get_mjcb_time() is before
    timed_model, timed_data = _model()
    for _ in range(11):
        mujoco.mj_step(timed_model, timed_data)
    assert timed_data.qpos.tobytes() == untimed_state.tobytes()
    assert timed_data.timer[mujoco.mjtTimer.mjTIMER_STEP].duration > 0.0  # MuJoCo's default: timed
    assert np.isfinite(untimed_state).all()
