"""The GIL is released while a simulation steps; no memory grows over 100 create/run/destroy cycles."""
import threading
import time

import gridsph
from conftest import tiny_case


def test_gil_released_while_stepping():
    case = tiny_case(t_end=0.2)
    sim = gridsph.Simulation(case)
    ticks = 0
    stop = threading.Event()

    def count():
        nonlocal ticks
        while not stop.is_set():
            ticks += 1
            time.sleep(0)

    th = threading.Thread(target=count)
    th.start()
    t0 = time.perf_counter()
    sim.step(400)
    wall = time.perf_counter() - t0
    stop.set()
    th.join()
    # Held through the steps, the GIL would let the counter run only at the switch interval (5 ms)
    # between passes; released, it runs all along: far more than one tick per 5 ms.
    assert ticks > 10 * wall / 0.005, (ticks, wall)


def test_busy_from_another_thread():
    sim = gridsph.Simulation(tiny_case(t_end=0.2))
    errors = []
    th = threading.Thread(target=lambda: sim.step(300))
    th.start()
    while th.is_alive():
        try:
            sim.particles()
        except RuntimeError as e:
            errors.append(str(e))
            break
    th.join()
    assert not errors or "busy" in errors[0]


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4


def cycle():
    sim = gridsph.Simulation(tiny_case(t_end=0.005))
    sim.run()
    sim.particles()
    sim.gauges()


def test_no_leak_over_100_cycles():
    for _ in range(10):  # the allocator's and OpenMP's pools settle first
        cycle()
    before = rss_kib()
    for _ in range(100):
        cycle()
    grown = rss_kib() - before
    assert grown < 2048, f"RSS grew by {grown} KiB over 100 cycles"
