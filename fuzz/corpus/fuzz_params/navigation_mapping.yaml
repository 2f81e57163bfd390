{publish_rate_hz: 4.0}
