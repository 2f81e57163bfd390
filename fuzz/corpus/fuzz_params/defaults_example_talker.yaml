{rate_hz: 10, text: hello, samples: 4, frame_id: world}
