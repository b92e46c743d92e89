"""The car and the closed loop: MuJoCo model, tires, road, driveline, steering, driver, runner,
scenarios, metrics, recording."""
