# Docker tests (label docker): written by the docker work; skipped where no Docker daemon answers.
