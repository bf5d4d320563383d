"""The pymunk side of the sandbox: the world (field, walls, obstacles) and the robot body."""
