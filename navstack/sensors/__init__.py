"""Sensors: the only way a controller learns about obstacles.

Contract: ``sensor.sense(world, position, rng)`` returns a :class:`SensorReading` whose
``detections`` (closest point, distance, obstacle id per convex piece within range, with the
sensor's bounded noise) go to the controller; its ``exact`` field carries the noiseless values
for the simulator's own bookkeeping (metrics), never for the controller.
"""

from navstack.sensors.range_sensor import Detection, RangeSensor, RangeSensorConfig, SensorReading

__all__ = ["Detection", "RangeSensor", "RangeSensorConfig", "SensorReading"]
