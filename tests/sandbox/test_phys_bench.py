"""The physics benchmark runs and reports its figures (timings are printed, never asserted)."""

import re

from sandbox import bench


def test_physics_bench_prints_steps_per_second_and_ratio(capsys):
    assert bench.main(["--only", "physics", "--seconds", "1", "--repeats", "1"]) == 0
    out = capsys.readouterr().out
    assert "240 steps" in out
    assert re.search(r"simulation .* steps/s", out)
    assert re.search(r"ratio\s+\d+\.\d\d", out)
    assert "update_many" in out


def test_bench_scenario_is_sixty_seconds_of_gotos():
    config = bench.bench_scenario()
    assert config.duration == 60.0
    assert config.sim.physics_hz == 240.0
    assert config.timeline_end >= config.duration
