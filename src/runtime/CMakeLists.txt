# runtime (filled below)
