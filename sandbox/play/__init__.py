"""Live play in the browser: drive a scenario's robot with the keyboard or a gamepad, then
save the drive as a scenario that replays it exactly.

`sandbox play [SCENARIO]` starts `server.PlayServer` on 127.0.0.1 and opens the page. The
pipeline is the batch one driven by the wall clock: the page's input -> `GamepadState`
-> the same `Simulation` and program, tick by tick (`live`, paced by `pacing`) -> the
project's renderer (`frames`) -> JPEG frames over the WebSocket. A save (`save`) is an
ordinary scenario file with the recorded `[[gamepad]]` timeline (`timeline`).
"""

from sandbox.play.live import LiveRun
from sandbox.play.server import PlayServer, ServerThread

__all__ = ["LiveRun", "PlayServer", "ServerThread"]
