# service/store: the SQLite persistence of plans, missions, transitions, marks, target statuses and events.
plumbline_module(NAME service_store
  SOURCES sqlite_db.cpp store_schema.cpp store.cpp
  PUBLIC_DEPS plumbline::missions_plan plumbline::missions_sequencer
  PRIVATE_DEPS SQLite::SQLite3 Threads::Threads)
