"""The paper's figures, drawn from statistics tables and piles only."""
