// a shared library that is not a tactex backend
extern "C" int tactex_something_else() { return 42; }
