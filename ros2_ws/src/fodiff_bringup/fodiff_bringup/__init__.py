"""fodiff system level: scenario files, recorder, replay, report and process launcher."""
