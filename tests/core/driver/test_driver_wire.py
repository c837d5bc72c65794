"""The step objects wired through float64 'messages' reproduce the headless driver bit for bit.

Each snapshot is packed into raw float64 bytes (as CDR carries float64[]/Point fields) and
rebuilt on the receiving side; robots are served and spray commands delivered in shuffled
orders, as separate processes would see them. Nothing but those bytes crosses over.
"""

import random
import struct

import numpy as np
from fodiff_core.driver import run
from fodiff_core.scenario import PRESETS
from fodiff_core.system import ActuatorStep, CoordinatorStep, FieldStep, SprayCommandData


def _wire(values):
    """Send float64 values over a byte 'wire' and read them back."""
    data = struct.pack(f"<{len(values)}d", *values)
    return list(struct.unpack(f"<{len(values)}d", data))


def _run_over_the_wire(scenario, n_steps, seed):
    shuffle = random.Random(seed).shuffle
    field = FieldStep(scenario)
    coordinator = CoordinatorStep(scenario)
    actuators = [ActuatorStep(scenario, i) for i in range(scenario.robots.count)]
    states = {a.robot_id: _wire(a.state().position) for a in actuators}
    amounts = []
    for k in range(n_steps + 1):
        snapshot = field.state()
        amounts.append(_wire([snapshot.amount])[0])
        sensors = np.array(_wire(snapshot.sensors.tolist()), dtype=np.float64)
        arrivals = list(states.items())
        shuffle(arrivals)
        coverage = coordinator.update(k, sensors, dict(arrivals))
        cells = {
            cell.robot_id: _wire([*cell.centroid, cell.mass, cell.mean]) for cell in coverage.cells
        }
        order = list(actuators)
        shuffle(order)
        commands = []
        for actuator in order:
            cx, cy, mass, mean = cells[actuator.robot_id]
            command = actuator.control(k, (cx, cy), mass, mean)
            x, y, rate = _wire([*command.position, command.rate])
            commands.append(SprayCommandData(command.step, command.robot_id, (x, y), rate))
            states[actuator.robot_id] = _wire(actuator.advance().position)
        if k < n_steps:
            shuffle(commands)
            field.advance(commands)
    return np.array(amounts)


def test_wired_step_objects_equal_the_headless_driver_bit_for_bit():
    scenario = PRESETS["moving"]
    headless = run(scenario, duration=1.6)  # 400 steps: control from 250, refreshes 250..400
    wired = _run_over_the_wire(scenario, headless.n_steps, seed=7)
    assert np.array_equal(wired, headless.amount)
    assert headless.amount[-1] < headless.amount[250]  # control acted in the compared window
