"""The ECU: signal conditioning, estimation, ABS, ESC, brake distribution and arbitration.
numpy only; reads sensors, speaks in pressures, knows no actuator."""
