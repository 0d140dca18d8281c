// Unguessable identifiers: 128 bits from OpenSSL's CSPRNG, in hex (record generations, the forwarding secret).
#ifndef SGPLAN_SERVER_RANDOM_IDS_H_
#define SGPLAN_SERVER_RANDOM_IDS_H_

#include <string>

namespace sgplan::server {

// 32 lowercase hex digits.
std::string RandomHex128();

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_RANDOM_IDS_H_
