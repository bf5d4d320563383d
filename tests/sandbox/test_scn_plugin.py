"""The pytest plugin: scenario files as test items, only when asked."""

from __future__ import annotations

from sandbox.scenario import bundled_scenarios

pytest_plugins = ["pytester"]

GOOD = bundled_scenarios()["lecture-combined"].read_text()
BAD = GOOD.replace("p_robot_y = 72", "p_robot_y = 70")


def _layout(pytester):
    folder = pytester.mkdir("scen")
    (folder / "good.toml").write_text(GOOD)
    (folder / "bad.toml").write_text(BAD)
    (folder / "no_expect.toml").write_text("[[commands]]\nwait = 0.1\n")
    (folder / "broken.toml").write_text(GOOD.replace("wait = 1.0", "wait = -1") + "\n")
    pytester.makepyfile(test_plain="def test_plain():\n    assert True\n")
    return folder


def test_nothing_is_collected_unless_asked(pytester):
    _layout(pytester)
    result = pytester.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(passed=1)


def test_scenarios_option_collects_files_with_expectations(pytester):
    _layout(pytester)
    result = pytester.runpytest("-p", "no:cacheprovider", "--scenarios", "scen", "-v")
    result.assert_outcomes(passed=2, failed=2)  # test_plain + good; bad + broken
    result.stdout.fnmatch_lines(["*scen/bad.toml::bad FAILED*", "*scen/good.toml::good PASSED*"])
    text = result.stdout.str()
    assert "no_expect" not in text
    # The failure reads as the expectation table, in the file's units, not a traceback.
    result.stdout.fnmatch_lines(
        [
            "*bad.toml: 1 of 5 expectations failed:*",
            "*scenario*expectation*expected*measured*error*verdict*",
            "*lecture-combined*expect?0? p_robot_y @ end*70 in*72 in*+2 (tol 0.01) in*FAIL*",
        ]
    )
    result.stdout.fnmatch_lines(["*broken.toml: scenario does not validate:*", "*commands?0?.wait: must be > 0 (got -1)*"])
    assert "Traceback" not in text


def test_ini_setting_collects_when_no_paths_are_given(pytester):
    _layout(pytester)
    pytester.makeini("[pytest]\nsandbox_scenarios = scen/good.toml\n")
    result = pytester.runpytest("-p", "no:cacheprovider")
    result.assert_outcomes(passed=2)
    # Explicit paths win: the ini's scenarios are not added to them.
    result = pytester.runpytest("-p", "no:cacheprovider", "test_plain.py")
    result.assert_outcomes(passed=1)
