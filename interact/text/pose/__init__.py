"""Pose meaning: body-frame features, the posecode and posture tables, captions, the pose-text
score and the learned pose-text alignment."""
