// Boost.URL's compiled part (Debian ships no libboost_url): built once here, used by request_target.cpp.
#include <boost/url/src.hpp>
