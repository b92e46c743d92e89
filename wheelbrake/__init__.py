"""One wheel's brake-by-wire actuator: plant, pressure controllers, tuning, identification and
baseline actuators, vectorised over N corners (corner order FL FR RL RR). numpy + scipy only."""
