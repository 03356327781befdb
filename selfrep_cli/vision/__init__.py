"""Recognition of self from the onboard camera (thesis §3.2, fig. 3.4–3.5)."""
