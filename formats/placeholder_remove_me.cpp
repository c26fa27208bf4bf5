namespace formats {}
