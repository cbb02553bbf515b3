// Replaced as the GA lands.
