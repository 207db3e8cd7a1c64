/*
 * CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320, init and final
 * xor 0xFFFFFFFF; crc32("123456789") = 0xCBF43926), nibble-table form: 64
 * bytes of table, two lookups per byte. Compiled into the firmware and the
 * host decoder alike. Context: any (I), pure.
 */
#ifndef FIRMWARE_CRC32_H
#define FIRMWARE_CRC32_H

#include <stddef.h>
#include <stdint.h>

uint32_t crc32_I(const uint8_t *data, size_t len);

#endif
