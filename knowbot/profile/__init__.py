"""Learning each user (thesis chapter 5): sensing descriptors and referring expressions (§5.1), spatial
preference regions with transfer (§5.2)."""
