"""Analysis: reports and pictures of schedules, policy comparison, the paper's benchmark."""
