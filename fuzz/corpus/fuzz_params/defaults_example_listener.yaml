{log_each: true}
