{publish_rate_hz: 2.0}
